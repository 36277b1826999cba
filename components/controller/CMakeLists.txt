# beatsync_control: the control laws (no DDS).
beatsync_add_library(beatsync_control
  SOURCES src/gpc.cpp src/feedback.cpp src/rhmpc.cpp src/tracking_law.cpp src/prediction.cpp src/feedback_only.cpp src/ownership_return.cpp src/approach.cpp src/state_cadence.cpp
  DEPS beatsync_common beatsync_robot Eigen3::Eigen)

# beatsync-controller: the node (primary or hot standby on robot/command).
beatsync_add_executable(beatsync-controller SOURCES node.cpp DEPS beatsync_method beatsync_health beatsync_idl)
