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
    walk/feedback.cpp
  DEPS gs::robot_model Eigen3::Eigen nlohmann_json::nlohmann_json)


gs_executable(gs-bench-walk SOURCES bench/bench_walk.cpp DEPS gs::walk)

# the runtime: a session with a server, joint control, the walk trial and its fitness
gs_library(agent_runtime
  SOURCES runtime/fitness.cpp runtime/robot_state.cpp runtime/joint_control.cpp runtime/session.cpp
          runtime/walk_diagnostics.cpp
          runtime/trainer.cpp runtime/walk_driver.cpp runtime/walk_measures.cpp runtime/trial.cpp
          runtime/monitor_recorder.cpp runtime/goto_steer.cpp runtime/walk_controller.cpp
  DEPS gs::walk gs::proto gs::net gs::robot_model Eigen3::Eigen nlohmann_json::nlohmann_json)

# walking to a target point (goto): its course (via points, facing, stopping on a point) on the
# walk controller and the steering of the runtime
gs_library(agent_goto SOURCES runtime/goto_walk.cpp DEPS gs::agent_runtime gs::walk)

# the walk as an optimizer objective: straight trials or walks to target points
gs_library(agent_objective SOURCES runtime/walk_objective.cpp DEPS gs::formats gs::agent_goto gs::agent_runtime
  nlohmann_json::nlohmann_json)

gs_executable(gaitswarm-agent
  SOURCES main.cpp cli_common.cpp cli_plan.cpp cli_trial.cpp cli_client.cpp cli_goto.cpp cli_evaluate.cpp cli_publish.cpp
  DEPS gs::agent_runtime gs::agent_goto gs::agent_objective gs::walk gs::log gs::cluster_client gs::command
       gs::formats Boost::program_options)
