# the swap program against bad peers, as processes on loopback
gs_add_test(swap_refusal_test SOURCES swap_refusal_test.cpp
  DEPS gs::swap gs::net gs::swarm nlohmann_json::nlohmann_json LABELS e2e)
target_compile_definitions(swap_refusal_test PRIVATE
  GS_MASTER_EXE="$<TARGET_FILE:gaitswarm-master>" GS_SWAP_EXE="$<TARGET_FILE:gaitswarm-swap>"
  GS_AGENT_EXE="$<TARGET_FILE:gaitswarm-agent>")
add_dependencies(swap_refusal_test gaitswarm-master gaitswarm-swap gaitswarm-agent)
# the swap program stops on SIGTERM while it waits for its master
gs_add_test(swap_signal_test SOURCES swap_signal_test.cpp
  DEPS gs::swap gs::net gs::swarm nlohmann_json::nlohmann_json LABELS e2e)
target_compile_definitions(swap_signal_test PRIVATE
  GS_MASTER_EXE="$<TARGET_FILE:gaitswarm-master>" GS_SWAP_EXE="$<TARGET_FILE:gaitswarm-swap>"
  GS_AGENT_EXE="$<TARGET_FILE:gaitswarm-agent>")
add_dependencies(swap_signal_test gaitswarm-swap)
