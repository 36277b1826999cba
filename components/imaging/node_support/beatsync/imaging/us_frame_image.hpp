// cv::Mat <-> us/frame (idl::UsFrame), for the nodes that make frames or read them (the
// simulator, the imaging node). Node-side: the imaging core itself knows no IDL type.
#pragma once

#include <opencv2/core.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "beatsync/idl/Imaging.h"

namespace beatsync::imaging {

// Fills the frame's image fields from an 8-bit single-channel image (rows packed: step = width).
inline void ToUsFrame(const cv::Mat& grey, double mm_per_px, idl::UsFrame* out) {
  CV_Assert(grey.type() == CV_8UC1);
  out->width(static_cast<std::uint32_t>(grey.cols));
  out->height(static_cast<std::uint32_t>(grey.rows));
  out->step(static_cast<std::uint32_t>(grey.cols));
  out->mm_per_px_x(mm_per_px);
  out->mm_per_px_y(mm_per_px);
  std::vector<std::uint8_t> px(static_cast<std::size_t>(grey.cols) * static_cast<std::size_t>(grey.rows));
  for (int r = 0; r < grey.rows; ++r)
    std::copy_n(grey.ptr<std::uint8_t>(r), grey.cols, px.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(grey.cols));
  out->pixels(std::move(px));
}

// What is wrong with a frame's layout (empty: nothing), before ImageOf may look at it.
inline std::string CheckUsFrame(const idl::UsFrame& f) {
  if (f.width() == 0 || f.height() == 0 || f.step() < f.width() ||
      f.pixels().size() < static_cast<std::size_t>(f.step()) * f.height())
    return std::to_string(f.width()) + "x" + std::to_string(f.height()) + " step " + std::to_string(f.step()) + " but " +
           std::to_string(f.pixels().size()) + " pixel bytes";
  return "";
}

// The frame's pixels as an image, without a copy (valid while the frame lives). Check first.
inline cv::Mat ImageOf(const idl::UsFrame& f) {
  return cv::Mat(static_cast<int>(f.height()), static_cast<int>(f.width()), CV_8UC1,
                 const_cast<std::uint8_t*>(f.pixels().data()), f.step());
}

}  // namespace beatsync::imaging
