# beatsync_console: the console's core (the Foxglove protocol, samples as JSON, the sessions,
# the send policy, per-node health, frames as JPEG), no DDS and no socket.
beatsync_add_library(beatsync_console
  SOURCES src/foxglove.cpp src/sample_json.cpp src/send_policy.cpp src/node_health.cpp src/hub.cpp src/frame_image.cpp
  DEPS beatsync_recorder beatsync_us_frame_image nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)

# beatsync_console_web: the HTTP and WebSocket server (websocketpp over standalone asio).
# C++17: websocketpp 0.8's headers do not compile as C++20.
beatsync_add_library(beatsync_console_web SOURCES src/web_server.cpp DEPS beatsync_console spdlog::spdlog Threads::Threads)
set_target_properties(beatsync_console_web PROPERTIES CXX_STANDARD 17)

# The page, built into the program (no share directory to find at run time).
set(BEATSYNC_CONSOLE_WEB_FILES ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/web/console.js
  ${CMAKE_CURRENT_SOURCE_DIR}/web/console.css)
set(BEATSYNC_CONSOLE_WEB_CPP ${CMAKE_CURRENT_BINARY_DIR}/console_web_files.cpp)
string(REPLACE ";" "|" BEATSYNC_CONSOLE_WEB_FILE_LIST "${BEATSYNC_CONSOLE_WEB_FILES}")
add_custom_command(OUTPUT ${BEATSYNC_CONSOLE_WEB_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${BEATSYNC_CONSOLE_WEB_CPP} -DNAMESPACE=beatsync::console -DFUNCTION=WebFiles
          -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/web -DFILES=${BEATSYNC_CONSOLE_WEB_FILE_LIST}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${BEATSYNC_CONSOLE_WEB_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the console's page" VERBATIM)

# beatsync-console: the node (every topic to the browser and to Foxglove; a recording too).
beatsync_add_executable(beatsync-console SOURCES node.cpp ${BEATSYNC_CONSOLE_WEB_CPP}
  DEPS beatsync_console beatsync_console_web beatsync_health beatsync_dds)
