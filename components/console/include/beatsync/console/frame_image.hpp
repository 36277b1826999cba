// us/frame for a browser: the B-mode frame downscaled to at most `max_width` pixels wide (area
// averaging) and JPEG-encoded, as a foxglove.CompressedImage JSON object (timestamp, frame_id,
// format, base64 data), with the frame's own geometry beside it so that a view can draw the
// tracker's pixel coordinates (us/poi) on the smaller image.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "beatsync/idl/Imaging.h"

namespace beatsync::console {

struct FrameImageOptions {
  int max_width = 320;     // wider frames are downscaled to this, px
  int jpeg_quality = 75;   // 0..100
};

// Throws InputError naming the frame (its seq and source) if its layout is inconsistent.
nlohmann::json FrameToCompressedImage(const idl::UsFrame& frame, std::int64_t reception_ns,
                                      const FrameImageOptions& options);

// The JSON schema of those objects (Foxglove's CompressedImage, plus the geometry).
nlohmann::json CompressedImageSchema();

}  // namespace beatsync::console
