# tests of the physics half of gaitswarm-sim, one file per pipeline stage
foreach(stage IN ITEMS sim_model robot_build joints contacts step vision world_set)
  gs_add_test(sim_${stage}_test SOURCES ${stage}_test.cpp DEPS gs::sim_physics LABELS unit)
endforeach()
gs_add_test(sim_replay_test SOURCES replay_test.cpp DEPS gs::sim_physics nlohmann_json::nlohmann_json LABELS unit)
gs_add_test(sim_bench_test SOURCES bench_test.cpp DEPS gs::sim_bench LABELS unit)
gs_add_test(sim_server_test SOURCES server_test.cpp DEPS gs::sim_net LABELS e2e)
gs_add_test(sim_perception_wire_test SOURCES perception_wire_test.cpp DEPS gs::sim_net LABELS unit)
# the benchmark's own check: every path gives the same bytes (a short run; figures in its output)
add_test(NAME sim_perception_bench COMMAND gs-bench-perception 0.02)
set_tests_properties(sim_perception_bench PROPERTIES LABELS bench PASS_REGULAR_EXPRESSION "bytes identical on all paths")
# the walk recording of a real rcssserver3d, replayed over loopback (about 1 s a replay)
gs_add_test(sim_walk_replay_test SOURCES walk_replay_test.cpp DEPS gs::sim_net nlohmann_json::nlohmann_json LABELS e2e)
# the load client against an emulation of rcssserver3d's sync-mode joining
gs_add_test(sim_load_client_test SOURCES load_client_test.cpp DEPS gs::proto nlohmann_json::nlohmann_json LABELS e2e)
target_compile_definitions(sim_load_client_test PRIVATE GS_SIM_LOAD_EXE="$<TARGET_FILE:gaitswarm-sim-load>")
add_dependencies(sim_load_client_test gaitswarm-sim-load)
# the real server's See around UT Austin Villa's kick beam, replayed: lines in its order and orientation
gs_add_test(sim_see_replay_test SOURCES see_replay_test.cpp DEPS gs::sim_net nlohmann_json::nlohmann_json LABELS e2e)
