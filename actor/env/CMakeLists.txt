target_sources(qs_actor PRIVATE observation.cpp search_env.cpp batched_env.cpp)
