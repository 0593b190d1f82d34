# sim_server/: the physics half of gaitswarm-sim (no networking), the game, the network half and the executable.
gs_library(sim_physics
  SOURCES physics/sim_model.cpp physics/world.cpp physics/robot_build.cpp physics/joints.cpp
          physics/contacts.cpp physics/perceptors.cpp physics/vision.cpp physics/step.cpp
          physics/partitions.cpp physics/step_pool.cpp physics/world_set.cpp
  DEPS gs::robot_model Eigen3::Eigen PkgConfig::ODE Threads::Threads)

gs_library(sim_bench SOURCES bench.cpp DEPS gs::sim_physics)

gs_executable(gaitswarm-sim SOURCES main.cpp DEPS gs::sim_bench gs::log Boost::program_options)

# the game around the physics: teams, play modes, beams' rule, trainer commands, say and hear
# (no sockets)
gs_library(sim_game SOURCES game/play_mode.cpp game/teams.cpp game/say.cpp game/trainer.cpp game/game.cpp
  DEPS gs::sim_physics gs::proto)

# the network half: the rcssserver3d agent and monitor ports over Asio
gs_library(sim_net SOURCES net/perception_message.cpp net/monitor_view.cpp net/monitor_log_file.cpp net/server.cpp serve.cpp
  DEPS gs::sim_game gs::sim_physics gs::proto gs::net gs::files gs::log)
target_link_libraries(gaitswarm-sim PRIVATE gs::sim_net)

# a load client for any rcssserver3d-compatible server (scripts/bench/bench-sim.sh)
gs_executable(gaitswarm-sim-load SOURCES load/load_main.cpp
  DEPS gs::net gs::proto Boost::program_options nlohmann_json::nlohmann_json)

# to_message + format_perception per agent and cycle, before and after the reuse path
gs_executable(gs-bench-perception SOURCES bench_perception.cpp DEPS gs::sim_net)
