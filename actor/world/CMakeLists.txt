target_sources(qs_actor PRIVATE treemap.cpp floor_plan.cpp objects.cpp generate_world.cpp)

# Worlds must be identical on every machine (GenerateWorld's contract, checked by a golden digest).
# GCC contracts a*b+c into one FMA by default in C++ (-ffp-contract=fast), and with -march=native
# whether it can depends on the CPU, so the same seed could round differently on two hosts. The
# generator is cheap; it gets strict IEEE evaluation. (Source properties are directory-scoped:
# TARGET_DIRECTORY makes them apply to qs_actor, which is defined in actor/.)
set_source_files_properties(treemap.cpp floor_plan.cpp objects.cpp generate_world.cpp
                            TARGET_DIRECTORY qs_actor PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
