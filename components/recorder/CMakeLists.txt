# beatsync_recorder: the recording (one SQLite file per run, a table per topic) and the topic
# tables shared by the recorder, beatsync-replay and the run report.
beatsync_add_library(beatsync_recorder SOURCES src/sqlite_store.cpp src/topics.cpp src/stamp_correction.cpp src/run_report.cpp
  src/recorder_tables.cpp
  DEPS beatsync_common beatsync_idl SQLite::SQLite3)

# beatsync-recorder: the node.
beatsync_add_executable(beatsync-recorder SOURCES node.cpp DEPS beatsync_recorder beatsync_health)
# beatsync-replay: a recording back onto DDS.
beatsync_add_executable(beatsync-replay SOURCES replay.cpp DEPS beatsync_recorder beatsync_dds)
