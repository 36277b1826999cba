beatsync_add_test(dds_integration_tests
  SOURCES dds_profile_test.cpp ping_test.cpp launcher_test.cpp replay_test.cpp ecg_test.cpp safety_monitor_test.cpp
    two_carts_test.cpp clock_sync_test.cpp handoff_writer_test.cpp
  DEPS beatsync_dds beatsync_health beatsync_idl beatsync_recorder
  LABELS integration)
# The process tests run the node programs.
add_dependencies(dds_integration_tests beatsync-ping beatsync-launch beatsync-recorder beatsync-replay
  beatsync-ecg-source beatsync-ecg-detector beatsync-safety-monitor)

# DDS-Security: identities of a keystore deploy/security/make-keystore.sh makes (openssl).
# The robot's and the safety monitor's command_writers, on an open system.
beatsync_add_test(security_integration_tests SOURCES security_test.cpp command_writers_test.cpp
  DEPS beatsync_dds beatsync_idl LABELS integration)
add_dependencies(security_integration_tests beatsync-robot beatsync-safety-monitor)

# The console over DDS and sockets: its page, a Foxglove client, a stalled client, replay.
beatsync_add_test(console_integration_tests SOURCES console_test.cpp
  DEPS beatsync_console beatsync_ws_test_client LABELS integration)
add_dependencies(console_integration_tests beatsync-console beatsync-simulator beatsync-recorder)

# The console's page in headless Chromium over a drill of the whole system, alone on the machine.
# Skipped, saying so, where this machine has no Chromium (scripts/install-deps.sh installs it).
beatsync_add_test(console_browser_tests SOURCES console_page_test.cpp DEPS beatsync_browser_test_support
  LABELS integration SERIAL)
add_dependencies(console_browser_tests beatsync-console beatsync-drill beatsync-robot beatsync-simulator beatsync-imaging
  beatsync-ecg-detector beatsync-motion-predictor beatsync-controller beatsync-haptic-master beatsync-safety-monitor
  beatsync-recorder)

# The whole system live for 10 s (beatsync-live), alone on the machine.
beatsync_add_test(live_integration_tests SOURCES live_test.cpp DEPS beatsync_common nlohmann_json::nlohmann_json
  LABELS integration SERIAL)
add_dependencies(live_integration_tests beatsync-live beatsync-launch beatsync-robot beatsync-simulator beatsync-imaging
  beatsync-ecg-detector beatsync-motion-predictor beatsync-controller beatsync-haptic-master beatsync-safety-monitor
  beatsync-recorder)

# Failover drills (beatsync-drill), the whole system live, alone on the machine.
beatsync_add_test(drill_integration_tests SOURCES drill_test.cpp DEPS beatsync_common nlohmann_json::nlohmann_json
  LABELS integration SERIAL)
add_dependencies(drill_integration_tests beatsync-drill beatsync-robot beatsync-simulator beatsync-imaging
  beatsync-ecg-detector beatsync-motion-predictor beatsync-controller beatsync-haptic-master beatsync-safety-monitor
  beatsync-recorder)

# Every shipped node config in config/components/ loads and validates in its program.
set(node_configs
  "simulator|simulator|--scenario,bowthorpe2016-us"
  "imaging|imaging|"
  "ecg-detector|ecg_detector|"
  "ecg-source|ecg_source|--record,unused"
  "motion-predictor|motion_predictor|--system,bowthorpe2016-us"
  "controller|controller|--system,bowthorpe2016-us"
  "haptic-master|haptic_master|"
  "robot|robot|"
  "safety-monitor|safety_monitor|"
  "recorder|recorder|--output,unused.db"
  "console|console|")
foreach(entry IN LISTS node_configs)
  string(REPLACE "," ";" entry "${entry}")
  string(REPLACE "|" ";" fields "${entry}")
  list(GET fields 0 program)
  list(GET fields 1 file)
  list(LENGTH fields n)
  set(extra "")
  if(n GREATER 2)
    list(SUBLIST fields 2 -1 extra)
  endif()
  add_test(NAME node_config.${file}
    COMMAND beatsync-${program} ${extra} --config ${CMAKE_SOURCE_DIR}/config/components/${file}.yaml --print-config)
  set_tests_properties(node_config.${file} PROPERTIES LABELS unit
    ENVIRONMENT "BEATSYNC_CONFIG_DIR=${CMAKE_SOURCE_DIR}/config")
endforeach()
