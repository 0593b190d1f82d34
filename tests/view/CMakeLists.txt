# gaitswarm-view: the scene from monitor messages, the run folder, the frames (unit); the web
# server in-process and the program against a recorded monitor stream, a running gaitswarm-sim
# and Debian's chromium headless (e2e).
gs_add_test(view_run_watch_test SOURCES run_watch_test.cpp DEPS gs::view_core nlohmann_json::nlohmann_json LABELS unit)
gs_add_test(view_run_compare_test SOURCES run_compare_test.cpp DEPS gs::view_core nlohmann_json::nlohmann_json LABELS unit)
gs_add_test(view_own_sim_test SOURCES own_sim_test.cpp DEPS gs::view_net nlohmann_json::nlohmann_json LABELS unit)
gs_add_test(view_web_server_test SOURCES web_server_test.cpp DEPS gs::view_net nlohmann_json::nlohmann_json LABELS e2e)
if(TARGET gs::sim_net)
  gs_add_test(view_scene_test SOURCES scene_test.cpp DEPS gs::view_core gs::sim_net LABELS unit)
endif()
# the log player: the real server's log (unit); a walk recorded by gaitswarm-sim and by the agent (e2e)
gs_add_test(view_log_player_test SOURCES log_player_test.cpp DEPS gs::view_core LABELS unit)
if(TARGET gs::sim_net AND TARGET gs::agent_runtime)
  gs_add_test(view_log_round_trip_test SOURCES log_round_trip_test.cpp
    DEPS gs::view_core gs::sim_net gs::agent_runtime LABELS e2e)
endif()
# NOTE: the process helpers of tests/common/cluster_process.hpp also name the master and the
# swap; they are defined here so that the header compiles, and the test starts neither.
if(TARGET gaitswarm-sim AND TARGET gaitswarm-agent AND TARGET gaitswarm-master AND TARGET gaitswarm-swap)
  gs_add_test(view_e2e_test SOURCES view_e2e_test.cpp
    DEPS gs::proto gs::swarm Boost::headers nlohmann_json::nlohmann_json LABELS e2e)
  target_compile_definitions(view_e2e_test PRIVATE GS_VIEW_EXE="$<TARGET_FILE:gaitswarm-view>"
    GS_SIM_EXE="$<TARGET_FILE:gaitswarm-sim>" GS_AGENT_EXE="$<TARGET_FILE:gaitswarm-agent>"
    GS_MASTER_EXE="$<TARGET_FILE:gaitswarm-master>" GS_SWAP_EXE="$<TARGET_FILE:gaitswarm-swap>")
  add_dependencies(view_e2e_test gaitswarm-view gaitswarm-sim gaitswarm-agent)
  # the view's own simulator and agent (--gait), and runs compared (--run twice)
  gs_add_test(view_gait_e2e_test SOURCES view_gait_e2e_test.cpp
    DEPS gs::proto gs::swarm Boost::headers nlohmann_json::nlohmann_json LABELS e2e)
  target_compile_definitions(view_gait_e2e_test PRIVATE GS_VIEW_EXE="$<TARGET_FILE:gaitswarm-view>"
    GS_SIM_EXE="$<TARGET_FILE:gaitswarm-sim>" GS_AGENT_EXE="$<TARGET_FILE:gaitswarm-agent>"
    GS_MASTER_EXE="$<TARGET_FILE:gaitswarm-master>" GS_SWAP_EXE="$<TARGET_FILE:gaitswarm-swap>"
    GS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(view_gait_e2e_test gaitswarm-view gaitswarm-sim gaitswarm-agent)
endif()
# gaitswarm-view --log in Debian's chromium (the process helpers as for view_e2e_test)
if(TARGET gaitswarm-sim AND TARGET gaitswarm-agent AND TARGET gaitswarm-master AND TARGET gaitswarm-swap)
  gs_add_test(view_log_e2e_test SOURCES log_e2e_test.cpp
    DEPS gs::swarm Boost::headers nlohmann_json::nlohmann_json LABELS e2e)
  target_compile_definitions(view_log_e2e_test PRIVATE GS_VIEW_EXE="$<TARGET_FILE:gaitswarm-view>"
    GS_SIM_EXE="$<TARGET_FILE:gaitswarm-sim>" GS_AGENT_EXE="$<TARGET_FILE:gaitswarm-agent>"
    GS_MASTER_EXE="$<TARGET_FILE:gaitswarm-master>" GS_SWAP_EXE="$<TARGET_FILE:gaitswarm-swap>")
  add_dependencies(view_log_e2e_test gaitswarm-view)
endif()
