beatsync_add_test(simulator_unit_tests SOURCES scenario_test.cpp heart_test.cpp schedule_test.cpp DEPS beatsync_simulator Eigen3::Eigen)
