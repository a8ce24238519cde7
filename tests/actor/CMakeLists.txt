add_subdirectory(world)
add_subdirectory(sim)
add_subdirectory(belief)
add_subdirectory(env)
