# Run configs: the text format and overrides, scenario presets, and the validation of every
# section and of the rules between sections (ValidateRunConfig).
target_sources(qs_common PRIVATE text_config.cpp scenario.cpp env_config.cpp ppo_config.cpp storage_config.cpp
                                 observation_inputs.cpp
                                 run_config.cpp)
# Scenario resolution feeds world generation, which must be identical on every machine: strict
# IEEE evaluation as for actor/world (see actor/world/CMakeLists.txt).
set_source_files_properties(scenario.cpp TARGET_DIRECTORY qs_common PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
