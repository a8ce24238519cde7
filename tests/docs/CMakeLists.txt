# Checks of docs/ against the sources: docs/design.md §5's package and library tables against
# deploy/setup.sh and the find_package calls of the CMake files (a second; no build needed).
add_test(NAME Docs.DesignListsTheDependenciesSetupInstallsAndCMakeFinds
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/docs/dependencies_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.DesignListsTheDependenciesSetupInstallsAndCMakeFinds PROPERTIES LABELS docs TIMEOUT 60)
# Every command of the README and docs/ that starts one of our binaries, run with --help added:
# the flags and commands it names exist (a few seconds).
add_test(NAME Docs.EveryCommandNamesFlagsItsBinaryHas
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/docs/commands_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:qs-train>)
set_tests_properties(Docs.EveryCommandNamesFlagsItsBinaryHas PROPERTIES LABELS docs TIMEOUT 120)
