// us/frame as a CompressedImage: downscaled, JPEG, the geometry beside it; bad frames refused.
#include "beatsync/console/frame_image.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "beatsync/common/error.hpp"
#include "test_support.hpp"

namespace beatsync::console {
namespace {

std::vector<std::uint8_t> FromBase64(const std::string& s) {
  const std::string bytes = testing::DecodeBase64(s);
  return {bytes.begin(), bytes.end()};
}

idl::UsFrame Frame(int w, int h) {
  idl::UsFrame f;
  f.width(w);
  f.height(h);
  f.step(w);
  f.mm_per_px_x(0.1);
  f.mm_per_px_y(0.1);
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w * h));
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) px[static_cast<std::size_t>(r * w + c)] = c < w / 2 ? 20 : 220;  // dark left, bright right
  f.pixels(px);
  f.header().seq(3);
  f.header().source_id("simulator");
  f.header().stamp_acquired_ns(5'000'000'123);
  return f;
}

TEST(FrameImage, AWideFrameIsDownscaledAndDecodesToWhatItShowed) {
  const auto j = FrameToCompressedImage(Frame(640, 480), 42, {320, 90});
  EXPECT_EQ(j["format"], "jpeg");
  EXPECT_EQ(j["width"], 640);
  EXPECT_DOUBLE_EQ(j["scale"].get<double>(), 0.5);
  EXPECT_EQ(j["timestamp"]["sec"], 5);
  EXPECT_EQ(j["timestamp"]["nsec"], 123);
  EXPECT_EQ(j["frame_id"], "simulator");
  EXPECT_EQ(j["seq"], 3);
  const auto bytes = FromBase64(j["data"]);
  const cv::Mat img = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 320);
  EXPECT_EQ(img.rows, 240);
  EXPECT_NEAR(img.at<std::uint8_t>(120, 40), 20, 6);
  EXPECT_NEAR(img.at<std::uint8_t>(120, 280), 220, 6);
}

TEST(FrameImage, ANarrowFrameKeepsItsSize) {
  const auto j = FrameToCompressedImage(Frame(200, 100), 0, {320, 75});
  EXPECT_DOUBLE_EQ(j["scale"].get<double>(), 1.0);
  EXPECT_EQ(cv::imdecode(FromBase64(j["data"]), cv::IMREAD_GRAYSCALE).cols, 200);
}

TEST(FrameImage, AFrameWhosePixelsDoNotFillItsLayoutIsRefusedByName) {
  auto f = Frame(64, 64);
  f.pixels().resize(100);
  try {
    FrameToCompressedImage(f, 0, {});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("seq 3 from 'simulator'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace beatsync::console
