# One gtest binary per folder under test; gtest_discover_tests gives one CTest entry per test.
# qs_add_test(name sources... [PROPERTIES LABELS x TIMEOUT s ...]): the properties go to every
# CTest entry of the binary (ctest -L x, and a timeout that fits multi-process tests).
function(qs_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 qs "" "" "PROPERTIES")
  add_executable(${name} ${qs_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set(properties)
  if(qs_PROPERTIES)
    set(properties PROPERTIES ${qs_PROPERTIES})
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60 ${properties})
endfunction()

add_subdirectory(common)
add_subdirectory(actor)
add_subdirectory(learner)
add_subdirectory(integration)
add_subdirectory(deploy)
add_subdirectory(docs)  # checks of docs/ against the sources
if(QS_PYTHON)
  add_subdirectory(python)  # the Python module (python/)
endif()

# The layering of docs/design.md (actor and learner siblings over common; includes, CMake links,
# no tests/ header outside tests/), on the sources.
add_test(NAME Layering.ActorAndLearnerAreSiblingsOverCommon COMMAND bash ${PROJECT_SOURCE_DIR}/tests/layering.sh)
# A lean clone: no tracked file over 16 MB, models/ under 64 MB, no video over 1 MiB, records gzipped.
add_test(NAME Repository.StaysLeanToClone COMMAND bash ${PROJECT_SOURCE_DIR}/tests/lean_clone_test.sh ${PROJECT_SOURCE_DIR})
