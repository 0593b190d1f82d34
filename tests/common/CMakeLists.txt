gs_add_test(robot_model_test SOURCES robot_model_test.cpp DEPS gs::robot_model LABELS unit)
