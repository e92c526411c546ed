cmake_minimum_required(VERSION 3.22)
project(pursuit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(PURSUIT_BUILD_TESTS "Build unit, integration and system tests" ON)
option(PURSUIT_BUILD_BENCH "Build benchmarks in tests/bench" ON)
# The sanitizer presets run the unit and integration tests only (.ci/run): no system tests there.
option(PURSUIT_BUILD_SYSTEM_TESTS "Build the system tests in tests/system" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(PursuitWarnings)
include(PursuitDependencies)
include(PursuitIdl)

# Binaries land in one folder so the CLI finds the services beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

if(PURSUIT_BUILD_TESTS)
  enable_testing()
endif()

# Order matters: libraries first, then the robots, the generated messages, transport and services.
foreach(dir libs/core libs/sim libs/perception libs/learn libs/eval libs/coord robots idl
            libs/transport services)
  if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    message(FATAL_ERROR "${dir}/CMakeLists.txt is missing")
  endif()
  add_subdirectory(${dir})
endforeach()

if(PURSUIT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
