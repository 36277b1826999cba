# beatsync_imaging: the POI tracker on B-mode frames and the frame sources (OpenCV, no DDS).
# beatsync_registration: the image-to-robot geometry (the tracker's and the simulated scanner's).
beatsync_add_library(beatsync_registration SOURCES src/registration.cpp DEPS beatsync_common opencv_core)
beatsync_add_library(beatsync_imaging SOURCES src/tracker.cpp src/frame_source.cpp
  DEPS beatsync_registration opencv_core opencv_imgproc opencv_videoio)

# beatsync_us_frame_image: cv::Mat <-> us/frame for the nodes that make or read frames.
add_library(beatsync_us_frame_image INTERFACE)
target_include_directories(beatsync_us_frame_image INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/node_support)
target_link_libraries(beatsync_us_frame_image INTERFACE beatsync_idl opencv_core)

# beatsync-imaging: the node (us/frame or a file/device -> us/poi).
beatsync_add_executable(beatsync-imaging SOURCES node.cpp DEPS beatsync_imaging beatsync_us_frame_image beatsync_health beatsync_idl)
