# scripts/experiments/experiment.sh end to end: experiment 1 with its smallest budget into a temp folder.
add_executable(experiment_e2e_test experiment_e2e_test.cpp)
target_link_libraries(experiment_e2e_test PRIVATE gs_catch_main nlohmann_json::nlohmann_json)
target_include_directories(experiment_e2e_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(experiment_e2e_test PRIVATE GS_BUILD_DIR="${PROJECT_BINARY_DIR}"
  GS_EXPERIMENT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/experiments/experiment.sh")
gs_warnings(experiment_e2e_test)
add_dependencies(experiment_e2e_test gaitswarm-master gaitswarm-swap gaitswarm-agent gaitswarm-sim)
catch_discover_tests(experiment_e2e_test PROPERTIES LABELS e2e TIMEOUT 400)
