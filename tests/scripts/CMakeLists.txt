# scripts/: the Python side's tests, run by ctest like the others (Debian's /usr/bin/python3, as
# the scripts' own first lines).
find_program(GS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(GS_PYTHON3)
  # scripts/lib/gs_formats.py and scripts/analysis/upgrade-run-files.py (the C++ side: tests/common/formats_test)
  add_test(NAME scripts_gs_formats COMMAND ${GS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/gs_formats_test.py)
  set_tests_properties(scripts_gs_formats PROPERTIES LABELS unit TIMEOUT 60)
  # scripts/experiments/turning-test.py on gaitswarm-sim (Table 3 with repeats, cut to 2 angles x 2 walks)
  add_test(NAME scripts_turning_test COMMAND ${GS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/turning_test_test.py ${CMAKE_BINARY_DIR})
  set_tests_properties(scripts_turning_test PROPERTIES LABELS e2e TIMEOUT 600)
  # scripts/experiments/waypoint-course.py on gaitswarm-sim (both courses, 2 walks each)
  add_test(NAME scripts_waypoint_course COMMAND ${GS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/waypoint_course_test.py ${CMAKE_BINARY_DIR})
  set_tests_properties(scripts_waypoint_course PROPERTIES LABELS e2e TIMEOUT 600)
  # scripts/lib/refine.py: run.sh's refine stage on hand-made run folders
  add_test(NAME scripts_refine COMMAND ${GS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/refine_test.py)
  set_tests_properties(scripts_refine PROPERTIES LABELS unit TIMEOUT 60)
  # scripts/lib/validate.py: run.sh's validation stage's candidates, flags and keys
  add_test(NAME scripts_validate COMMAND ${GS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validate_test.py)
  set_tests_properties(scripts_validate PROPERTIES LABELS unit TIMEOUT 60)
  # scripts/run.sh with a refine stage after two starts (refine.starts) and the validation stage, the fast walk cut small
  add_test(NAME scripts_run_starts COMMAND ${GS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_starts_test.py ${CMAKE_BINARY_DIR})
  set_tests_properties(scripts_run_starts PROPERTIES LABELS e2e TIMEOUT 900)
endif()
