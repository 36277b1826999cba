# beatsync_bench: the simulated world and the bench modes, on simulated time (no DDS).
beatsync_add_library(beatsync_bench
  SOURCES src/world.cpp src/predict.cpp src/track.cpp src/track_methods.cpp src/model_oracle.cpp src/image.cpp src/simulated_site.cpp
  DEPS beatsync_simulator beatsync_method beatsync_motion beatsync_ecg beatsync_safety beatsync_robot beatsync_control beatsync_haptic beatsync_imaging)
beatsync_add_executable(beatsync-bench SOURCES main.cpp live_latency.cpp
  DEPS beatsync_bench beatsync_launch beatsync_recorder nlohmann_json::nlohmann_json)
target_compile_definitions(beatsync-bench PRIVATE BEATSYNC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
