# beatsync_safety: the safety monitor's decisions (stream watch, cardiac state machine, limits, the mode), no DDS.
beatsync_add_library(beatsync_safety SOURCES src/stream_watch.cpp src/cardiac_state.cpp src/limits.cpp src/forecast_watch.cpp src/mode_arbiter.cpp
  DEPS beatsync_common beatsync_control)
# beatsync-safety-monitor: the node.
beatsync_add_executable(beatsync-safety-monitor SOURCES node.cpp DEPS beatsync_safety beatsync_control beatsync_health beatsync_idl)
