beatsync_add_test(common_unit_tests
  SOURCES config_test.cpp clock_test.cpp clock_offset_test.cpp fault_injection_test.cpp stats_test.cpp process_test.cpp host_stall_probe_test.cpp periodic_test.cpp qrs_revision_test.cpp realtime_start_test.cpp session_key_memo_test.cpp shm_ports_test.cpp writer_authority_test.cpp node_test.cpp logging_test.cpp
  DEPS beatsync_common)
