# beatsync_haptic: the surgeon's side: the scripted surgeon and the evdev mapping (no DDS).
beatsync_add_library(beatsync_haptic SOURCES src/surgeon_script.cpp src/evdev.cpp DEPS beatsync_common)
# beatsync-haptic-master: the node (script, replay or evdev -> surgeon/command).
beatsync_add_executable(beatsync-haptic-master SOURCES node.cpp
  DEPS beatsync_haptic beatsync_system beatsync_recorder beatsync_health beatsync_idl)
