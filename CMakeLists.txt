cmake_minimum_required(VERSION 3.25)
project(beatsync VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BEATSYNC_WERROR "Treat compiler warnings as errors" OFF)
option(BEATSYNC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BEATSYNC_BUILD_TESTS "Build the test suite" ON)
option(BEATSYNC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(BeatsyncWarnings)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio imgcodecs)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Where nodes and tools find config/ when BEATSYNC_CONFIG_DIR is not set.
set(BEATSYNC_DEFAULT_CONFIG_DIR "${CMAKE_SOURCE_DIR}/config")

if(BEATSYNC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(deploy)
if(BEATSYNC_BUILD_TESTS)
  add_subdirectory(tests)
  # What every node links, for the dependency-rule test (tests/dependency_rule_test.py).
  include(BeatsyncLinkClosure)
  beatsync_write_link_closure(${CMAKE_BINARY_DIR}/link-closure.txt
    beatsync-robot beatsync-controller beatsync-motion-predictor beatsync-haptic-master beatsync-imaging
    beatsync-ecg-detector beatsync-ecg-source beatsync-safety-monitor beatsync-recorder beatsync-replay
    beatsync-console beatsync-simulator beatsync-bench beatsync-live)
  add_test(NAME dependency_rule
    COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/dependency_rule_test.py ${CMAKE_BINARY_DIR}/link-closure.txt)
  set_tests_properties(dependency_rule PROPERTIES LABELS unit)
  # The commands the README and docs show (tests/commands_test.py).
  add_test(NAME documented_commands
    COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/commands_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${BEATSYNC_DEFAULT_CONFIG_DIR})
  set_tests_properties(documented_commands PROPERTIES LABELS integration TIMEOUT 600)
endif()
if(BEATSYNC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
