#include "beatsync/console/frame_image.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <vector>

#include "beatsync/common/error.hpp"
#include "beatsync/console/sample_json.hpp"
#include "beatsync/imaging/us_frame_image.hpp"

namespace beatsync::console {

using nlohmann::json;

json FrameToCompressedImage(const idl::UsFrame& frame, std::int64_t reception_ns, const FrameImageOptions& options) {
  const std::string wrong = imaging::CheckUsFrame(frame);
  if (!wrong.empty())
    throw InputError("us/frame seq " + std::to_string(frame.header().seq()) + " from '" + frame.header().source_id() +
                     "': " + wrong);
  cv::Mat image = imaging::ImageOf(frame);
  const double scale = image.cols > options.max_width ? static_cast<double>(options.max_width) / image.cols : 1.0;
  cv::Mat small;
  if (scale < 1.0)
    cv::resize(image, small, cv::Size(), scale, scale, cv::INTER_AREA);
  else
    small = image;
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, std::clamp(options.jpeg_quality, 0, 100)});
  const std::int64_t stamp = frame.header().stamp_acquired_ns();
  return {{"timestamp", {{"sec", stamp / 1'000'000'000}, {"nsec", stamp % 1'000'000'000}}},
          {"frame_id", frame.header().source_id()},
          {"format", "jpeg"},
          {"data", Base64(jpeg.data(), jpeg.size())},
          {"seq", frame.header().seq()},
          {"reception_ns", reception_ns},
          {"stamp_published_ns", frame.header().stamp_published_ns()},
          {"width", frame.width()},
          {"height", frame.height()},
          {"scale", scale},
          {"mm_per_px_x", frame.mm_per_px_x()},
          {"mm_per_px_y", frame.mm_per_px_y()}};
}

json CompressedImageSchema() {
  json time = {{"type", "object"},
               {"properties", {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}}}};
  json p = {{"timestamp", time},
            {"frame_id", {{"type", "string"}}},
            {"format", {{"type", "string"}}},
            {"data", {{"type", "string"}, {"contentEncoding", "base64"}}},
            {"seq", {{"type", "integer"}}},
            {"reception_ns", {{"type", "integer"}}},
            {"stamp_published_ns", {{"type", "integer"}}},
            {"width", {{"type", "integer"}, {"description", "the frame's width before downscaling, px"}}},
            {"height", {{"type", "integer"}}},
            {"scale", {{"type", "number"}, {"description", "image px per frame px"}}},
            {"mm_per_px_x", {{"type", "number"}}},
            {"mm_per_px_y", {{"type", "number"}}}};
  return {{"title", "foxglove.CompressedImage"}, {"type", "object"}, {"properties", p}};
}

}  // namespace beatsync::console
