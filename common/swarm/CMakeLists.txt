# common/swarm/: the swarm core (CLPSO, plain PSO, the PCLPSO exchange, the in-process runner,
# the CLPSO paper's benchmark functions). Pure: no transport, no logging.
gs_library(swarm
  SOURCES rng.cpp params.cpp particle.cpp exchange.cpp runner.cpp benchmarks.cpp
  DEPS Eigen3::Eigen)
