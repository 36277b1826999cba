beatsync_add_test(console_unit_tests
  SOURCES foxglove_test.cpp sample_json_test.cpp send_policy_test.cpp node_health_test.cpp hub_test.cpp frame_image_test.cpp
  DEPS beatsync_console)
