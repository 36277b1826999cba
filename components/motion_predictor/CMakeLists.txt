# beatsync_motion: upsamplers, predictors and the estimators built from them (no DDS).
beatsync_add_library(beatsync_motion
  SOURCES src/signal_history.cpp src/hermite.cpp src/fourier_ekf.cpp src/periodic_predictors.cpp src/pipeline.cpp src/beat_template.cpp src/beat_template_clock.cpp src/beat_template_bins.cpp src/beat_template_fit.cpp src/beat_template_select.cpp src/factory.cpp
  DEPS beatsync_common Eigen3::Eigen)

# beatsync-motion-predictor: the node (us/poi + ecg/wave -> motion/predicted). It runs a method
# file resolved in the system (beatsync_method), as the bench's own rows do.
beatsync_add_executable(beatsync-motion-predictor SOURCES node.cpp DEPS beatsync_method beatsync_health beatsync_idl)
