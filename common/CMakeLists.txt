# common/: what every process shares: logging setup and the robot model data.
gs_embed_text(${PROJECT_SOURCE_DIR}/data/nao_model.json nao_model_json
              ${PROJECT_BINARY_DIR}/generated/nao_model_json.cpp)

gs_library(log SOURCES log.cpp DEPS spdlog::spdlog)
# files written whole (write_atomically) and elapsed time (timing.hpp, header only)
gs_library(files SOURCES files.cpp)
# the run files' and the trial result's format versions, converted on read (docs/formats.md)
gs_library(formats SOURCES formats.cpp DEPS nlohmann_json::nlohmann_json)
gs_library(robot_model
  SOURCES robot_model.cpp ${PROJECT_BINARY_DIR}/generated/nao_model_json.cpp
  DEPS Eigen3::Eigen PRIVATE_DEPS nlohmann_json::nlohmann_json)
add_subdirectory(swarm)
if(proto IN_LIST GS_FOLDERS)
  add_subdirectory(net)
  add_subdirectory(cluster)
  add_subdirectory(command)
endif()
