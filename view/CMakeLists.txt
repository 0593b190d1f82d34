# view/: gaitswarm-view, a browser view of a simulator's scene and of a run's progress.
# The page (web/) is compiled into the program, so a build tree and an install find it alike;
# Three.js is read at run time from Debian's libjs-three.
foreach(asset IN ITEMS index.html view.js view.css compare.js log_bar.js)
  string(MAKE_C_IDENTIFIER "view_${asset}" symbol)
  string(REPLACE "view_view_" "view_" symbol "${symbol}")
  gs_embed_text(${CMAKE_CURRENT_SOURCE_DIR}/web/${asset} ${symbol} ${PROJECT_BINARY_DIR}/generated/${symbol}.cpp)
  list(APPEND view_assets ${PROJECT_BINARY_DIR}/generated/${symbol}.cpp)
endforeach()

# pure: monitor messages and run files in, scene and frames out (no sockets)
gs_library(view_core SOURCES scene.cpp run_watch.cpp run_compare.cpp frames.cpp log_player.cpp
  DEPS gs::proto gs::robot_model Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE_DEPS gs::formats)

# the network half: the monitor link, the web server (Boost.Beast), the page, the wiring
gs_library(view_net SOURCES monitor_link.cpp web_server.cpp assets.cpp own_sim.cpp app.cpp ${view_assets}
  DEPS gs::view_core gs::net gs::files spdlog::spdlog Boost::headers PRIVATE_DEPS nlohmann_json::nlohmann_json)

gs_executable(gaitswarm-view SOURCES main.cpp DEPS gs::view_net gs::log Boost::program_options)
install(TARGETS gaitswarm-view RUNTIME DESTINATION bin)

# a stand-in browser for the benchmark (scripts/bench/bench-view.sh)
gs_executable(gs-view-probe SOURCES bench/view_probe.cpp
  DEPS gs::net Boost::headers Boost::program_options nlohmann_json::nlohmann_json)
