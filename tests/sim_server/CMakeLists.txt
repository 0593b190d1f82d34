# tests of the physics half of gaitswarm-sim, one file per pipeline stage
foreach(stage IN ITEMS sim_model robot_build joints contacts step vision world_set)
  gs_add_test(sim_${stage}_test SOURCES ${stage}_test.cpp DEPS gs::sim_physics LABELS unit)
endforeach()
gs_add_test(sim_replay_test SOURCES replay_test.cpp DEPS gs::sim_physics nlohmann_json::nlohmann_json LABELS unit)
gs_add_test(sim_bench_test SOURCES bench_test.cpp DEPS gs::sim_bench LABELS unit)
gs_add_test(sim_server_test SOURCES server_test.cpp DEPS gs::sim_net LABELS e2e)
