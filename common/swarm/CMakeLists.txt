# common/swarm/: the swarm core (CLPSO, plain PSO, the PCLPSO exchange, the in-process runner,
# the CLPSO paper's benchmark functions). Pure: no transport, no logging.
# the settings of a run (Params, plain data and its validator): the floor under proto's cluster
# messages, which carry them as they are
gs_library(swarm_params SOURCES params.cpp)
gs_library(swarm
  SOURCES rng.cpp particle.cpp exchange.cpp runner.cpp benchmarks.cpp
  DEPS gs::swarm_params Eigen3::Eigen)
# the generational algorithms of pagmo2 (CMA-ES, xNES, SaDE, generational PSO) driven one
# generation per round by ask and tell, and their in-process runner
gs_library(swarm_pagmo
  SOURCES generational.cpp generation_runner.cpp
  DEPS gs::swarm Pagmo::pagmo PRIVATE_DEPS nlohmann_json::nlohmann_json)
