# common/command: the command objective (an external program evaluates a position: params file,
# command template, time limit, fitness back; its own server when asked) and its child processes.
gs_library(command SOURCES process.cpp command_config.cpp command_objective.cpp
  DEPS nlohmann_json::nlohmann_json spdlog::spdlog)
