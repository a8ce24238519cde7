# qs-analysis (deploy/analysis/): pytest (python3-pytest) through CTest, one entry per file, as
# tests/python/ does. Each test writes its fixture files into a tmp_path; the plot tests skip
# without gnuplot. Only the interpreter is needed: the package is standard library only.
foreach(name records fmt cli compare_curves models_table ablation_tables failure_table entropy_milestones
             flight_profile world_calibration time_to_result seed_test)
  add_test(NAME Analysis.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # No __pycache__ in the source tree, from the tests or from the qs-analysis they run.
  set_tests_properties(Analysis.${name} PROPERTIES LABELS python TIMEOUT 120 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endforeach()
