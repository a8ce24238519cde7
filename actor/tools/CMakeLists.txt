# Drawing shared by the actor-side tools, and qs-render.
target_sources(qs_actor PRIVATE draw.cpp)
add_executable(qs-render qs_render.cpp)
target_link_libraries(qs-render PRIVATE qs_actor)
