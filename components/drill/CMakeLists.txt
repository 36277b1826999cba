# beatsync_drill: failover drills' scripts and their judgement from the recording (beatsync-drill).
beatsync_add_library(beatsync_drill SOURCES src/script.cpp src/judge.cpp DEPS beatsync_recorder beatsync_common yaml-cpp)
