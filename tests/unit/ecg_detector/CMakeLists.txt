beatsync_add_test(ecg_unit_tests SOURCES wavelet_test.cpp detector_test.cpp wfdb_test.cpp scorer_test.cpp two_lead_test.cpp DEPS beatsync_ecg beatsync_simulator)
