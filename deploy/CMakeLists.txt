# beatsync_launch: running a deployment manifest (used by beatsync-launch and beatsync-live).
beatsync_add_library(beatsync_launch SOURCES launcher/src/manifest.cpp launcher/src/launcher.cpp launcher/src/cart_link.cpp launcher/src/thread_report.cpp DEPS beatsync_common)
target_include_directories(beatsync_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/launcher/include)
target_compile_definitions(beatsync_launch PRIVATE BEATSYNC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# beatsync-launch: starts the nodes of a manifest, forwards their output, stops them cleanly.
beatsync_add_executable(beatsync-launch SOURCES launcher/main.cpp DEPS beatsync_launch)
# beatsync-live: the system live, then the run's report (README's main job).
beatsync_add_executable(beatsync-live SOURCES live/main.cpp DEPS beatsync_launch beatsync_bench beatsync_recorder nlohmann_json::nlohmann_json)
target_compile_definitions(beatsync-live PRIVATE BEATSYNC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# beatsync-drill: the live system through a script of faults, judged from its recording.
beatsync_add_executable(beatsync-drill SOURCES drill/main.cpp DEPS beatsync_launch beatsync_bench beatsync_drill beatsync_dds beatsync_idl nlohmann_json::nlohmann_json)
target_compile_definitions(beatsync-drill PRIVATE BEATSYNC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
