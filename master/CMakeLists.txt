# master/: Algorithm 1 of the gait paper. Today the in-process mode (the whole PCLPSO run in
# memory on a benchmark function) and the CLPSO table program; the distributed mode comes later.
gs_library(master_cli SOURCES cli_in_process.cpp
  DEPS gs::swarm gs::log Boost::program_options PRIVATE_DEPS nlohmann_json::nlohmann_json)
gs_executable(gaitswarm-master SOURCES main.cpp DEPS gs::master_cli)
gs_executable(gs-table-clpso SOURCES table_clpso.cpp DEPS gs::swarm Boost::program_options)

if(GS_BUILD_TESTS)
  # the in-process mode end to end: a short run prints one JSON object with the required keys
  add_test(NAME master_in_process_json
    COMMAND gaitswarm-master --in-process --objective sphere --dim 5 --particles 10
            --evaluations 2000 --seed 3 --json)
  set_tests_properties(master_in_process_json PROPERTIES LABELS e2e
    PASS_REGULAR_EXPRESSION "^\\{.*\"best_fitness\":[0-9.e+-]+.*\"best_position\":\\[[^]]+\\].*\"evaluations\":20[0-9][0-9][,}]")
  add_test(NAME master_rejects_bad_params
    COMMAND gaitswarm-master --in-process --particles 1 --evaluations 100)
  set_tests_properties(master_rejects_bad_params PROPERTIES LABELS e2e
    PASS_REGULAR_EXPRESSION "particles = 1 is out of range \\(allowed: 2 to")
  add_test(NAME master_listen_not_in_yet COMMAND gaitswarm-master --listen 127.0.0.1:0)
  set_tests_properties(master_listen_not_in_yet PROPERTIES LABELS e2e
    PASS_REGULAR_EXPRESSION "not in yet")
endif()
