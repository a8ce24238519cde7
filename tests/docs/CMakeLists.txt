# Checks of docs/ against the sources: docs/design.md §5's package and library tables against
# deploy/setup.sh and the find_package calls of the CMake files (a second; no build needed).
add_test(NAME Docs.DesignListsTheDependenciesSetupInstallsAndCMakeFinds
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/docs/dependencies_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.DesignListsTheDependenciesSetupInstallsAndCMakeFinds PROPERTIES LABELS docs TIMEOUT 60)
