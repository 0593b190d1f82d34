# agent/: the walk engine as a pure library (gs::walk) and the gaitswarm-agent program.
gs_library(walk
  SOURCES
    walk/gait_params.cpp
    walk/footsteps.cpp
    walk/references.cpp
    walk/tridiagonal.cpp
    walk/com_solver.cpp
    walk/swing.cpp
    walk/leg_kinematics.cpp
    walk/walk_engine.cpp
  DEPS gs::robot_model Eigen3::Eigen nlohmann_json::nlohmann_json)

gs_executable(gaitswarm-agent
  SOURCES main.cpp cli_plan.cpp
  DEPS gs::walk gs::log Boost::program_options)

gs_executable(gs-bench-walk SOURCES bench/bench_walk.cpp DEPS gs::walk)
