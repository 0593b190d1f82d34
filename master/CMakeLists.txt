# master/: Algorithm 1 of the gait paper. The in-process mode (the whole PCLPSO run in memory on a
# benchmark function, gs::master_cli), the distributed master (gs::master: --listen) and the
# CLPSO table program. The process tests are in tests/master/.
gs_library(master_cli SOURCES cli_in_process.cpp
  DEPS gs::master gs::swarm gs::swarm_pagmo gs::log Boost::program_options PRIVATE_DEPS nlohmann_json::nlohmann_json)
gs_library(master SOURCES run_config.cpp report.cpp master.cpp
  DEPS gs::cluster gs::command gs::net gs::files gs::formats gs::swarm gs::swarm_pagmo gs::walk gs::log nlohmann_json::nlohmann_json)
gs_executable(gaitswarm-master SOURCES main.cpp DEPS gs::master_cli gs::master)
gs_executable(gs-table-clpso SOURCES table_clpso.cpp
  DEPS gs::swarm gs::swarm_pagmo Boost::program_options nlohmann_json::nlohmann_json)
