# glassgrind: arc-spline corner planning and material-removal simulation for
# flat-glass edge grinding.  SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
project(glassgrind VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GLASSGRIND_WERROR "Treat warnings as errors (on in CI)" OFF)
option(GLASSGRIND_TESTS "Build the Catch2 test suite" ON)
option(GLASSGRIND_BENCH "Build the Google Benchmark programs" ON)
option(GLASSGRIND_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(GLASSGRIND_FUZZ "Build libFuzzer targets (needs clang)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)

include(cmake/glassgrind_module.cmake)

add_subdirectory(geometry)
add_subdirectory(process)
add_subdirectory(planner)
add_subdirectory(removal)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(app)

if(GLASSGRIND_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLASSGRIND_BENCH)
  add_subdirectory(bench)
endif()
if(GLASSGRIND_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
