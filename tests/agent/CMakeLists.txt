# Tests of agent/: one file per component of the walk engine.
gs_add_test(gait_params_test SOURCES gait_params_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(tridiagonal_test SOURCES tridiagonal_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(com_solver_test SOURCES com_solver_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(footsteps_test SOURCES footsteps_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(references_test SOURCES references_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(swing_test SOURCES swing_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(leg_kinematics_test SOURCES leg_kinematics_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(walk_engine_test SOURCES walk_engine_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(fitness_test SOURCES fitness_test.cpp DEPS gs::agent_runtime LABELS unit)
gs_add_test(feedback_test SOURCES feedback_test.cpp DEPS gs::walk LABELS unit)
gs_add_test(joint_control_test SOURCES joint_control_test.cpp DEPS gs::agent_runtime LABELS unit)
gs_add_test(robot_state_test SOURCES robot_state_test.cpp DEPS gs::agent_runtime nlohmann_json::nlohmann_json LABELS unit)
gs_add_test(goto_steer_test SOURCES goto_steer_test.cpp DEPS gs::agent_goto LABELS unit)
# the trial's side channel for gaitswarm-view --gait (a file of the executable, tested on its own)
gs_add_test(cli_publish_test SOURCES cli_publish_test.cpp DEPS gs::walk nlohmann_json::nlohmann_json LABELS unit)
target_sources(cli_publish_test PRIVATE ${PROJECT_SOURCE_DIR}/agent/cli_publish.cpp)
# the placement and the command flow of the walk driver against a scripted robot (no server)
gs_add_test(walk_driver_test SOURCES walk_driver_test.cpp DEPS gs::agent_runtime LABELS unit)
gs_add_test(walk_controller_test SOURCES walk_controller_test.cpp DEPS gs::agent_runtime LABELS unit)
# the seeded placement of a walk-to-targets evaluation's points and its config (no server)
gs_add_test(target_placement_test SOURCES target_placement_test.cpp DEPS gs::agent_objective LABELS unit)
# a replay server on loopback, no simulator: the agent's commands whatever the server's clock reads
gs_add_test(clock_replay_test SOURCES clock_replay_test.cpp DEPS gs::agent_runtime nlohmann_json::nlohmann_json LABELS e2e)
target_compile_definitions(clock_replay_test PRIVATE GS_GAITS_DIR="${PROJECT_SOURCE_DIR}/configs/gaits")
if(TARGET gs::sim_net)
  gs_add_test(trial_e2e_test SOURCES trial_e2e_test.cpp DEPS gs::agent_objective gs::sim_net LABELS e2e)
  target_compile_definitions(trial_e2e_test PRIVATE GS_GAITS_DIR="${PROJECT_SOURCE_DIR}/configs/gaits")
  gs_add_test(goto_e2e_test SOURCES goto_e2e_test.cpp DEPS gs::agent_goto gs::sim_net nlohmann_json::nlohmann_json LABELS e2e)
  target_compile_definitions(goto_e2e_test PRIVATE GS_GAITS_DIR="${PROJECT_SOURCE_DIR}/configs/gaits")
  gs_add_test(attitude_e2e_test SOURCES attitude_e2e_test.cpp DEPS gs::agent_runtime gs::sim_net LABELS e2e)
endif()

# the command line: no server gives a clear error and a non-zero exit at once
add_test(NAME agent_trial_without_server COMMAND gaitswarm-agent trial --gait default --port 1 --timeout-ms 2000)
set_tests_properties(agent_trial_without_server PROPERTIES LABELS e2e TIMEOUT 20
  PASS_REGULAR_EXPRESSION "cannot connect to 127.0.0.1:1")
add_test(NAME agent_trial_bad_flag COMMAND gaitswarm-agent trial --gait default --duration -1)
set_tests_properties(agent_trial_bad_flag PROPERTIES LABELS e2e TIMEOUT 20
  PASS_REGULAR_EXPRESSION "duration = -1.* must be in")
# goto's points take negative numbers as they are (the option parser would read -3 as a flag):
# parsed, it goes on to connect; a point with one number or off the field is named
add_test(NAME agent_goto_negative_numbers
  COMMAND gaitswarm-agent goto --target 7.5 -3 --via -1 -2 --via -.5 2 --x -4 --port 1 --monitor-port 1 --timeout-ms 2000)
set_tests_properties(agent_goto_negative_numbers PROPERTIES LABELS e2e TIMEOUT 20
  PASS_REGULAR_EXPRESSION "cannot connect to 127.0.0.1:1")
add_test(NAME agent_goto_via_odd COMMAND gaitswarm-agent goto --target 7.5 -3 --via -1 --port 1 --monitor-port 1)
set_tests_properties(agent_goto_via_odd PROPERTIES LABELS e2e TIMEOUT 20
  PASS_REGULAR_EXPRESSION "--via takes two numbers per point, X Y; got 1")
add_test(NAME agent_goto_via_off_field COMMAND gaitswarm-agent goto --target 1 1 --via 2 2 --via -16 0 --port 1 --monitor-port 1)
set_tests_properties(agent_goto_via_off_field PROPERTIES LABELS e2e TIMEOUT 20
  PASS_REGULAR_EXPRESSION "via point 2 [(]-16[.]0+, 0[.]0+[)] is off the 30 m x 20 m field")
add_test(NAME agent_goto_bad_stop_radius COMMAND gaitswarm-agent goto --target 1 1 --stop-radius 0.001 --port 1 --monitor-port 1)
set_tests_properties(agent_goto_bad_stop_radius PROPERTIES LABELS e2e TIMEOUT 20
  PASS_REGULAR_EXPRESSION "stop_radius = 0.001000 must be in [[]0.02, 5[]] m")

# the plan command as a user runs it: its defaults work together
if(TARGET gaitswarm-agent)
  gs_add_test(cli_plan_test SOURCES cli_plan_test.cpp DEPS gs::walk LABELS e2e)
  target_compile_definitions(cli_plan_test PRIVATE GS_AGENT_EXE="$<TARGET_FILE:gaitswarm-agent>")
  add_dependencies(cli_plan_test gaitswarm-agent)
  gs_add_test(cli_evaluate_test SOURCES cli_evaluate_test.cpp DEPS nlohmann_json::nlohmann_json LABELS e2e)
  target_compile_definitions(cli_evaluate_test PRIVATE GS_AGENT_EXE="$<TARGET_FILE:gaitswarm-agent>")
  target_include_directories(cli_evaluate_test PRIVATE ${PROJECT_SOURCE_DIR})  # tests/support/process.hpp
  add_dependencies(cli_evaluate_test gaitswarm-agent)
endif()
