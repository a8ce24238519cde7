# In-process training (envs + network + PPO in one process), the launcher and the validator
# (--eval-every), and qs-train on top of them.
add_library(qs_train STATIC in_process_trainer.cpp launcher.cpp validator.cpp)
target_include_directories(qs_train PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_train PUBLIC qs_actor_service qs_actor_eval qs_learner)  # qs_actor_eval: the validator
add_executable(qs-train qs_train.cpp)
target_link_libraries(qs-train PRIVATE qs_train)
# qs-train starts these from its own folder.
add_dependencies(qs-train qs-learner qs-actor qs-eval)
