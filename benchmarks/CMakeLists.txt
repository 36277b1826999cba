# Google Benchmark programs (speed goals are measured here, never asserted in tests).
find_package(benchmark REQUIRED)
function(beatsync_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE beatsync_warnings benchmark::benchmark ${ARG_DEPS})
  target_compile_definitions(${name} PRIVATE BEATSYNC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endfunction()
beatsync_add_benchmark(ecg_benchmark SOURCES ecg_benchmark.cpp DEPS beatsync_ecg)
beatsync_add_benchmark(imaging_benchmark SOURCES imaging_benchmark.cpp DEPS beatsync_imaging beatsync_simulator)
# DDS-Security's per-message costs in Fast DDS's plugin, and the session-key memo's saving.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
beatsync_add_benchmark(security_benchmark SOURCES security_benchmark.cpp DEPS beatsync_dds OpenSSL::Crypto ${CMAKE_DL_LIBS})
# beatsync-console-probe: stalled clients and the page against a running console (scripts/console_cost.sh).
# It drives Chromium with the tests' DevTools client, so it is built with the tests.
if(TARGET beatsync_browser_test_support)
  add_executable(beatsync-console-probe console_probe.cpp)
  target_link_libraries(beatsync-console-probe PRIVATE beatsync_warnings beatsync_browser_test_support beatsync_console
    CLI11::CLI11)
endif()
