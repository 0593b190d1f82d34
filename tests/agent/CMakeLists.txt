# Tests of agent/: one file per component of the walk engine.
gs_add_test(gait_params_test SOURCES gait_params_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(tridiagonal_test SOURCES tridiagonal_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(com_solver_test SOURCES com_solver_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(footsteps_test SOURCES footsteps_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(references_test SOURCES references_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(swing_test SOURCES swing_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(leg_kinematics_test SOURCES leg_kinematics_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(walk_engine_test SOURCES walk_engine_test.cpp DEPS gs::walk LABELS unit)
