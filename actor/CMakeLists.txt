# qs_actor: worlds, simulation, belief, the SearchEnv and baselines; qs_actor_eval (eval/) and
# qs_actor_service (service/) build on it.
add_library(qs_actor STATIC)
target_include_directories(qs_actor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_actor PUBLIC qs_common embree opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio ZLIB::ZLIB)
add_subdirectory(world)
add_subdirectory(sim)
add_subdirectory(belief)
add_subdirectory(env)
add_subdirectory(tools)
add_subdirectory(baselines)
add_subdirectory(eval)
add_subdirectory(service)
