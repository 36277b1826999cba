beatsync_add_test(motion_unit_tests
  SOURCES hermite_test.cpp fourier_ekf_test.cpp periodic_predictors_test.cpp beat_template_test.cpp pipeline_test.cpp coast_limit_test.cpp
  DEPS beatsync_motion)
