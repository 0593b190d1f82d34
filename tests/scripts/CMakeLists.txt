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
endif()
