# beatsync_safety: the safety monitor's decisions (stream watch, cardiac phase), no DDS.
beatsync_add_library(beatsync_safety SOURCES src/stream_watch.cpp src/cardiac_phase.cpp src/cardiac_state.cpp DEPS beatsync_common)
# beatsync-safety-monitor: the node.
beatsync_add_executable(beatsync-safety-monitor SOURCES node.cpp DEPS beatsync_safety beatsync_health beatsync_idl)
