# NOTE: every file holds both [unit] and [property] cases (Catch tags: `sexp_test [property]`).
# gs_add_test passes LABELS through catch_discover_tests, which splits a two-item list into
# separate words, so one CTest label per file is all that survives; these files use "unit".
gs_add_test(sexp_test SOURCES sexp_test.cpp DEPS gs::proto LABELS unit)
gs_add_test(framing_test SOURCES framing_test.cpp DEPS gs::proto LABELS unit)
gs_add_test(agent_messages_test SOURCES agent_messages_test.cpp DEPS gs::proto LABELS unit)
gs_add_test(monitor_messages_test SOURCES monitor_messages_test.cpp DEPS gs::proto LABELS unit)
gs_add_test(monitor_log_test SOURCES monitor_log_test.cpp DEPS gs::proto LABELS unit)
gs_add_test(cluster_messages_test SOURCES cluster_messages_test.cpp DEPS gs::proto LABELS unit)
gs_add_test(perception_skip_test SOURCES perception_skip_test.cpp DEPS gs::proto LABELS unit)
