target_sources(qs_actor PRIVATE search_env.cpp batched_env.cpp)
