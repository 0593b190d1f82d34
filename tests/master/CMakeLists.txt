# the distributed master, swaps and clients as processes on loopback; the master's command line
gs_add_test(cluster_e2e_test SOURCES cluster_e2e_test.cpp
  DEPS gs::master gs::swarm nlohmann_json::nlohmann_json LABELS e2e)
# the generational algorithms (pagmo2's) through master, swap and clients
gs_add_test(generational_e2e_test SOURCES generational_e2e_test.cpp
  DEPS gs::master gs::swarm_pagmo nlohmann_json::nlohmann_json LABELS e2e)
target_compile_definitions(generational_e2e_test PRIVATE
  GS_MASTER_EXE="$<TARGET_FILE:gaitswarm-master>" GS_SWAP_EXE="$<TARGET_FILE:gaitswarm-swap>"
  GS_AGENT_EXE="$<TARGET_FILE:gaitswarm-agent>")
add_dependencies(generational_e2e_test gaitswarm-master gaitswarm-swap gaitswarm-agent)
target_compile_definitions(cluster_e2e_test PRIVATE
  GS_MASTER_EXE="$<TARGET_FILE:gaitswarm-master>" GS_SWAP_EXE="$<TARGET_FILE:gaitswarm-swap>"
  GS_AGENT_EXE="$<TARGET_FILE:gaitswarm-agent>")
add_dependencies(cluster_e2e_test gaitswarm-master gaitswarm-swap gaitswarm-agent)
gs_add_test(run_config_test SOURCES run_config_test.cpp DEPS gs::master gs::master_cli gs::swarm LABELS unit)
target_compile_definitions(run_config_test PRIVATE GS_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")

# the in-process mode end to end: a short run prints one JSON object with the required keys
add_test(NAME master_in_process_json
  COMMAND gaitswarm-master --in-process --objective sphere --dim 5 --particles 10
          --evaluations 2000 --seed 3 --json)
set_tests_properties(master_in_process_json PROPERTIES LABELS e2e
  PASS_REGULAR_EXPRESSION "^\\{.*\"best_fitness\":[0-9.e+-]+.*\"best_position\":\\[[^]]+\\].*\"evaluations\":20[0-9][0-9][,}]")
# the in-process runner reads a distributed run's config (configs/rastrigin.json: 2 swarms of 4)
add_test(NAME master_in_process_reads_run_config
  COMMAND gaitswarm-master --in-process --config ${PROJECT_SOURCE_DIR}/configs/rastrigin.json --iterations 3 --json)
set_tests_properties(master_in_process_reads_run_config PROPERTIES LABELS e2e
  PASS_REGULAR_EXPRESSION "\"iterations\":3,.*\"particles\":4,.*\"swarms\":2")
add_test(NAME master_in_process_refuses_a_walk
  COMMAND gaitswarm-master --in-process --config ${PROJECT_SOURCE_DIR}/configs/walk_forward.json)
set_tests_properties(master_in_process_refuses_a_walk PROPERTIES LABELS e2e
  PASS_REGULAR_EXPRESSION "--in-process runs a benchmark function; objective .walk_forward. needs the distributed mode")
add_test(NAME master_rejects_bad_params
  COMMAND gaitswarm-master --in-process --particles 1 --evaluations 100)
set_tests_properties(master_rejects_bad_params PROPERTIES LABELS e2e
  PASS_REGULAR_EXPRESSION "particles = 1 is out of range \\(allowed: 2 to")
add_test(NAME master_in_process_cmaes_json
  COMMAND gaitswarm-master --in-process --algorithm cmaes --algorithm-config "{\"sigma0\": 0.3}" --objective sphere
          --dim 5 --particles 10 --evaluations 2000 --seed 3 --json)
set_tests_properties(master_in_process_cmaes_json PROPERTIES LABELS e2e
  PASS_REGULAR_EXPRESSION "^\\{.*\"algorithm\":\"cmaes\".*\"evaluations\":2000,.*\"settings\":\\{[^}]*\"sigma0\":0.3")
add_test(NAME master_rejects_bad_algorithm COMMAND gaitswarm-master --in-process --algorithm cmaez --evaluations 100)
set_tests_properties(master_rejects_bad_algorithm PROPERTIES LABELS e2e
  PASS_REGULAR_EXPRESSION "algorithm 'cmaez' is not one of clpso, pso, cmaes, xnes, sade, pso_gen")
add_test(NAME master_rejects_bad_algorithm_setting
  COMMAND gaitswarm-master --in-process --algorithm xnes --algorithm-config "{\"gen\": 3}" --evaluations 100)
set_tests_properties(master_rejects_bad_algorithm_setting PROPERTIES LABELS e2e
  PASS_REGULAR_EXPRESSION "algorithm_config.gen is not a setting here")
add_test(NAME master_rejects_clpso_flag_for_sade COMMAND gaitswarm-master --in-process --algorithm sade --c1 1 --evaluations 100)
set_tests_properties(master_rejects_clpso_flag_for_sade PROPERTIES LABELS e2e
  PASS_REGULAR_EXPRESSION "--c1 is a setting of clpso and pso. sade takes its settings in --algorithm-config")
add_test(NAME master_listen_needs_out COMMAND gaitswarm-master --listen 127.0.0.1:0 --token t)
set_tests_properties(master_listen_needs_out PROPERTIES LABELS e2e PASS_REGULAR_EXPRESSION "needs --out DIR")
gs_add_test(report_test SOURCES report_test.cpp DEPS gs::master LABELS unit)

# scripts/cluster/netns-cluster.sh: master, swaps, clients and simulator on four network namespaces, one
# link cut for 10 s (about 30 s; needs root and iproute2, else CTest reports it skipped)
add_executable(netns_cluster_e2e_test netns_cluster_e2e_test.cpp)
target_link_libraries(netns_cluster_e2e_test PRIVATE gs_catch_main gs::swarm nlohmann_json::nlohmann_json)
target_include_directories(netns_cluster_e2e_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(netns_cluster_e2e_test PRIVATE GS_BUILD_DIR="${PROJECT_BINARY_DIR}"
  GS_NETNS_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/cluster/netns-cluster.sh"
  GS_MASTER_EXE="$<TARGET_FILE:gaitswarm-master>" GS_SWAP_EXE="$<TARGET_FILE:gaitswarm-swap>"
  GS_AGENT_EXE="$<TARGET_FILE:gaitswarm-agent>")
gs_warnings(netns_cluster_e2e_test)
add_dependencies(netns_cluster_e2e_test gaitswarm-master gaitswarm-swap gaitswarm-agent gaitswarm-sim)
catch_discover_tests(netns_cluster_e2e_test PROPERTIES LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 120)
# the command objective in a distributed run: fake agents as shell commands (no external agent)
gs_add_test(command_run_e2e_test SOURCES command_run_e2e_test.cpp
  DEPS gs::master gs::swarm nlohmann_json::nlohmann_json LABELS e2e)
target_compile_definitions(command_run_e2e_test PRIVATE
  GS_MASTER_EXE="$<TARGET_FILE:gaitswarm-master>" GS_SWAP_EXE="$<TARGET_FILE:gaitswarm-swap>"
  GS_AGENT_EXE="$<TARGET_FILE:gaitswarm-agent>" GS_SIM_EXE="$<TARGET_FILE:gaitswarm-sim>"
  GS_BUILD_DIR="${PROJECT_BINARY_DIR}" GS_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")
add_dependencies(command_run_e2e_test gaitswarm-master gaitswarm-swap gaitswarm-agent gaitswarm-sim)
