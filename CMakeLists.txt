cmake_minimum_required(VERSION 3.25)
project(gaitswarm VERSION 0.1.0 DESCRIPTION "Distributed PCLPSO gait optimization for simulated NAO robots" LANGUAGES CXX)

# ---- options ---------------------------------------------------------------------------------
option(GS_BUILD_TESTS "Build the Catch2 test suites and register them with CTest" ON)
option(GS_LONG_TESTS "Also register the suites tagged [long] (slow; off in the default run)" OFF)
option(GS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GS_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
set(GS_FOLDERS "common;proto;sim_server;agent;swap;master;view" CACHE STRING
    "Code folders to build (a subset speeds up work on one part; dependencies must be included)")
# a build folder configured before view/ existed holds the old default list: bring it up to date
if(GS_FOLDERS STREQUAL "common;proto;sim_server;agent;swap;master")
  message(STATUS "GS_FOLDERS: the cached default of an older checkout; adding view")
  set(GS_FOLDERS "common;proto;sim_server;agent;swap;master;view" CACHE STRING "Code folders to build" FORCE)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GsHelpers)

# ---- dependencies (Debian packages; scripts/setup/setup-deps.sh installs them) ---------------------
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(pagmo 2.18 REQUIRED)  # CMA-ES, xNES, SaDE, generational PSO (libpagmo-dev)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

if(GS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(GS_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2.13 REQUIRED)
  include(Catch)
endif()

# ---- code --------------------------------------------------------------------------------------
if("proto" IN_LIST GS_FOLDERS AND NOT "common" IN_LIST GS_FOLDERS)
  message(FATAL_ERROR "GS_FOLDERS: proto/ needs common/ (its cluster messages carry the swarm's "
                      "settings, common/swarm/params.hpp); add common")
endif()
foreach(folder IN LISTS GS_FOLDERS)
  # a source tree without one of them (the container's build copies only what it ships) skips it
  if(EXISTS ${PROJECT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  else()
    message(STATUS "GS_FOLDERS: ${folder}/ is not in this source tree; skipped")
  endif()
endforeach()

if(GS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
