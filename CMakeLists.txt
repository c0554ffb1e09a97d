# carepath: native planning and probabilistic verification for an assistive-care robot.
# Top-level build: three libraries (core, mdp, planner), the CLI, benchmarks and tests.
cmake_minimum_required(VERSION 3.25)
project(carepath VERSION 0.1.0 DESCRIPTION "Adaptive planning and native MDP verification for assistive-care robots" LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(CAREPATH_TOP_LEVEL ON)
else()
  set(CAREPATH_TOP_LEVEL OFF)
endif()

option(CAREPATH_BUILD_TESTS "Build the test suite" ${CAREPATH_TOP_LEVEL})
option(CAREPATH_BUILD_BENCH "Build the benchmark program" ${CAREPATH_TOP_LEVEL})
option(CAREPATH_BUILD_CLI "Build the carepath command-line tool" ON)
option(CAREPATH_WERROR "Treat warnings as errors" ${CAREPATH_TOP_LEVEL})
option(CAREPATH_BUILD_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(CAREPATH_TOP_LEVEL)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(CarepathWarnings)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SuiteSparse REQUIRED COMPONENTS KLU)  # KLU only (with AMD, COLAMD and BTF under it)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Random123 REQUIRED)
find_package(GMP REQUIRED)  # exact rational arithmetic (--exact)
if(CAREPATH_BUILD_CLI)
  find_package(CLI11 REQUIRED)
endif()

add_subdirectory(core)
add_subdirectory(mdp)
add_subdirectory(planner)

if(CAREPATH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(CAREPATH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(CAREPATH_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(CarepathInstall)
