#include "beatsync/imaging/frame_source.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "beatsync/common/error.hpp"
#include "test_support.hpp"

namespace beatsync::imaging {
namespace {

TEST(VideoFileSource, ReadsAnImageSequenceInOrderAsGreyStampedWithTheLatency) {
  const std::string dir = std::filesystem::path(testing::WriteTempFile("keep", "")).parent_path().string() + "/frames";
  std::filesystem::create_directories(dir);
  for (int i = 0; i < 3; ++i) {
    cv::Mat colour(48, 64, CV_8UC3, cv::Scalar(10 * i, 20 * i, 30 * i));  // B, G, R
    char name[64];
    std::snprintf(name, sizeof name, "/img_%04d.png", i);
    ASSERT_TRUE(cv::imwrite(dir + name, colour));
  }
  auto source = OpenVideoFile(dir + "/img_%04d.png", 5'000'000);
  for (int i = 0; i < 3; ++i) {
    const auto f = source->Next(1'000'000'000);
    ASSERT_TRUE(f.has_value()) << "frame " << i;
    EXPECT_EQ(f->image.type(), CV_8UC1);
    EXPECT_EQ(f->image.cols, 64);
    EXPECT_EQ(f->image.rows, 48);
    EXPECT_EQ(f->seq, static_cast<std::uint64_t>(i));
    EXPECT_EQ(f->acquired_ns, 995'000'000);
    // The grey level grows with the frame index (0.114 B + 0.587 G + 0.299 R).
    EXPECT_NEAR(f->image.at<std::uint8_t>(0, 0), 0.114 * 10 * i + 0.587 * 20 * i + 0.299 * 30 * i, 1.0);
  }
  EXPECT_FALSE(source->Next(0).has_value());  // the end of the sequence
}

TEST(VideoFileSource, AMissingFileIsAnErrorNamingIt) {
  try {
    OpenVideoFile("/nonexistent/beatsync/video.avi");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/beatsync/video.avi"), std::string::npos) << e.what();
  }
}

TEST(V4l2Source, AMissingDeviceIsAnErrorNamingIt) {
  try {
    OpenV4l2Device("/dev/video-beatsync-none");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/video-beatsync-none"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace beatsync::imaging
