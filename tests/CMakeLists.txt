# Test support: where the built programs and config/ are, and helpers to drive processes.
add_library(beatsync_test_support STATIC support/test_support.cpp)
target_include_directories(beatsync_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(beatsync_test_support PUBLIC beatsync_common beatsync_launch GTest::gtest nlohmann_json::nlohmann_json
                      PRIVATE beatsync_warnings)
target_compile_definitions(beatsync_test_support PRIVATE
  BEATSYNC_TEST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  BEATSYNC_TEST_CONFIG_DIR="${BEATSYNC_DEFAULT_CONFIG_DIR}"
  BEATSYNC_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Recordings built by hand through the recorder's own tables, for what reads recordings.
add_library(beatsync_recording_test_support STATIC support/synthetic_recording.cpp)
target_link_libraries(beatsync_recording_test_support PUBLIC beatsync_test_support beatsync_recorder PRIVATE beatsync_warnings)

# A WebSocket client for the console's tests (C++17: websocketpp 0.8 does not compile as C++20).
add_library(beatsync_ws_test_client STATIC support/ws_client.cpp)
target_include_directories(beatsync_ws_test_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(beatsync_ws_test_client PUBLIC Threads::Threads PRIVATE beatsync_warnings)
set_target_properties(beatsync_ws_test_client PROPERTIES CXX_STANDARD 17)
# Headless Chromium over the DevTools protocol, for the console's page.
add_library(beatsync_browser_test_support STATIC support/headless_chromium.cpp)
target_link_libraries(beatsync_browser_test_support PUBLIC beatsync_ws_test_client beatsync_test_support nlohmann_json::nlohmann_json
                      PRIVATE beatsync_warnings)

# beatsync_add_test(NAME SOURCES... DEPS... [LABELS ...]): a GoogleTest program, one ctest per TEST.
function(beatsync_add_test name)
  cmake_parse_arguments(ARG "SERIAL" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE beatsync_warnings beatsync_test_support GTest::gtest_main ${ARG_DEPS})
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  set(serial FALSE)
  if(ARG_SERIAL)
    set(serial TRUE)  # a whole live system: nothing else runs beside it
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" RUN_SERIAL ${serial} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(fuzz)
