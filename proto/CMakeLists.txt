# proto/: pure wire code, bytes in and values out (no sockets, no ODE, no logging). The one thing
# it takes from elsewhere is the swarm's settings (common/swarm/params.hpp, plain data), which the
# cluster's params message carries.
gs_library(proto
  SOURCES sexp.cpp framing.cpp detail/fields.cpp agent_messages.cpp perception_format.cpp agent_commands.cpp
          monitor_messages.cpp scene_graph.cpp monitor_log.cpp cluster_messages.cpp
  DEPS gs::swarm_params PRIVATE_DEPS nlohmann_json::nlohmann_json)

gs_executable(gs-bench-proto SOURCES bench/bench_proto.cpp DEPS gs::proto)

if(GS_FUZZ)
  # NOTE: the library gets libFuzzer's coverage hooks and ASan+UBSan; only the fuzz targets
  # link libFuzzer itself, and whatever links gs::proto gets the sanitizer runtimes.
  target_compile_options(gs_proto PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                          -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(gs_proto INTERFACE -fsanitize=address,undefined)
  add_subdirectory(fuzz)
endif()
