# beatsync_simulator: the simulated world (heart, breathing, ECG, position sensor), no DDS.
beatsync_add_library(beatsync_simulator
  SOURCES src/scenario.cpp src/heart.cpp src/ecg.cpp src/sensor.cpp src/ultrasound.cpp src/schedule.cpp
  DEPS beatsync_common beatsync_wfdb beatsync_haptic beatsync_registration opencv_core opencv_imgproc)

# beatsync-simulator: the node that publishes the simulated world on real time.
beatsync_add_executable(beatsync-simulator SOURCES node.cpp DEPS beatsync_simulator beatsync_system beatsync_us_frame_image beatsync_health beatsync_idl)
