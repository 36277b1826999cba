#include "beatsync/imaging/tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "beatsync/bench/image.hpp"
#include "test_support.hpp"

namespace beatsync::imaging {
namespace {

struct Scene {
  sim::UltrasoundConfig image;
  sim::UltrasoundImager imager{image, 1};
  PoiTracker tracker{TrackerConfig{}};
  TrackResult Track(double tip_mm, double poi_mm, sim::FrameTruth* truth = nullptr) {
    sim::FrameTruth t;
    const cv::Mat f = imager.Render(tip_mm, poi_mm, &t);
    if (truth) *truth = t;
    return tracker.Process(f);
  }
};

TEST(Tracker, FindsTipAndPoiWithAndWithoutContact) {
  Scene s;
  sim::FrameTruth t;
  TrackResult r = s.Track(26.0, 30.0, &t);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_TRUE(r.reacquired) << "the first frame runs Hough";
  EXPECT_FALSE(r.contact);
  EXPECT_NEAR(r.tip_mm, 26.0, 0.2);
  EXPECT_NEAR(r.poi_mm, 30.0, 0.2);
  EXPECT_NEAR(r.distance_mm, 4.0, 0.3) << "Approach 2: the frame-independent distance";
  r = s.Track(26.5, 30.5);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_FALSE(r.reacquired) << "later frames track in their ROIs";
  // Contact (approached frame by frame): the POI is where the shaft line meets the tissue edge.
  for (double tip = 27.0; tip < 30.5; tip += 0.5) ASSERT_TRUE(s.Track(tip, 30.5).valid);
  r = s.Track(30.8, 30.5, &t);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_TRUE(r.contact);
  EXPECT_NEAR(r.poi_mm, t.poi_mm, 0.2);
  EXPECT_NEAR(r.tip_mm, t.tip_mm, 0.2);
}

TEST(Tracker, BadFramesAreInvalidWithAReasonAndTheTrackerRecovers) {
  Scene s;
  ASSERT_TRUE(s.Track(26.0, 30.0).valid);
  auto expect_invalid = [&](const cv::Mat& f, const std::string& fragment) {
    const TrackResult r = s.tracker.Process(f);
    EXPECT_FALSE(r.valid);
    EXPECT_NE(r.reason.find(fragment), std::string::npos) << r.reason;
  };
  expect_invalid(cv::Mat(), "empty");
  expect_invalid(cv::Mat::zeros(480, 640, CV_8UC1), "black");
  expect_invalid(cv::Mat(480, 640, CV_8UC1, cv::Scalar(255)), "saturated");
  expect_invalid(cv::Mat::zeros(480, 640, CV_8UC3), "pixel type");
  expect_invalid(cv::Mat(240, 320, CV_8UC1, cv::Scalar(40)), "wrong size");
  // Tool absent: tissue only (the tool far outside the image).
  {
    sim::FrameTruth t;
    cv::Mat f = s.imager.Render(-200.0, 30.0, &t);
    const TrackResult r = s.tracker.Process(f);
    EXPECT_FALSE(r.valid);
    EXPECT_NE(r.reason.find("tool"), std::string::npos) << r.reason;
  }
  // Tissue absent: the tool only, over blood.
  {
    sim::UltrasoundConfig no_tissue = s.image;
    no_tissue.tissue_echo = no_tissue.blood_echo;
    sim::UltrasoundImager im(no_tissue, 2);
    sim::FrameTruth t;
    const TrackResult r = s.tracker.Process(im.Render(26.0, 30.0, &t));
    EXPECT_FALSE(r.valid);
    EXPECT_NE(r.reason.find("tissue"), std::string::npos) << r.reason;
  }
  // The image comes back: tracking recovers (Hough again).
  TrackResult r = s.Track(26.0, 30.0);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_TRUE(r.reacquired);
  EXPECT_NEAR(r.poi_mm, 30.0, 0.2);
}

TEST(Tracker, ARepeatedFrameIsFrozenAndTheNextFreshOneTracks) {
  Scene s;
  const cv::Mat f = s.imager.Render(26.0, 30.0, nullptr);
  ASSERT_TRUE(s.tracker.Process(f).valid);
  TrackResult r = s.tracker.Process(f.clone());
  EXPECT_FALSE(r.valid) << "the same pixels again: a frozen scanner, not a new measurement";
  EXPECT_NE(r.reason.find("frozen"), std::string::npos) << r.reason;
  r = s.tracker.Process(f.clone());
  EXPECT_FALSE(r.valid) << "every repeat, not only the first";
  r = s.Track(26.2, 30.2);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_NEAR(r.poi_mm, 30.2, 0.2);
  // Consecutive live frames of a still scene differ by their noise: never a repeat.
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(s.Track(26.2, 30.2).valid);
  // Off: a repeat is tracked like any frame.
  TrackerConfig off;
  off.min_frame_change = 0.0;
  PoiTracker t(off);
  ASSERT_TRUE(t.Process(f).valid);
  EXPECT_TRUE(t.Process(f.clone()).valid);
}

TEST(Tracker, NeighbourCorrelationTellsAnImageFromNoise) {
  Scene s;
  for (double poi : {25.0, 30.0, 38.0}) {
    const double rho = NeighbourCorrelation(s.imager.Render(poi - 4.0, poi, nullptr));
    EXPECT_GT(rho, 0.6) << "a rendered B-mode frame (PSF blur) at POI " << poi;
  }
  cv::Mat noise(480, 640, CV_8UC1);
  cv::RNG rng(1);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  EXPECT_NEAR(NeighbourCorrelation(noise), 0.0, 0.02) << "independent pixels";
  EXPECT_EQ(NeighbourCorrelation(cv::Mat(480, 640, CV_8UC1, cv::Scalar(7))), 0.0) << "no variance: no correlation";
}

TEST(Tracker, NoiseInsteadOfAnImageIsNeverAPoi) {
  // A corrupted frame (random bytes), at several grey ranges, while tracking and after.
  for (const int top : {255, 220, 180, 140}) {
    Scene s;
    ASSERT_TRUE(s.Track(26.0, 30.0).valid);
    ASSERT_TRUE(s.Track(26.0, 30.0).valid);
    cv::RNG rng(static_cast<std::uint64_t>(top));
    for (int i = 0; i < 5; ++i) {
      cv::Mat noise(480, 640, CV_8UC1);
      rng.fill(noise, cv::RNG::UNIFORM, 0, top + 1);
      const TrackResult r = s.tracker.Process(noise);
      EXPECT_FALSE(r.valid) << "noise up to " << top << ", frame " << i << ": POI " << r.poi_mm << " mm";
    }
    const TrackResult back = s.Track(26.0, 30.0);
    EXPECT_TRUE(back.valid) << back.reason;
  }
  // A real frame's pixels scrambled: its grey levels pass the black and saturation checks.
  Scene s;
  ASSERT_TRUE(s.Track(26.0, 30.0).valid);
  cv::Mat f = s.imager.Render(26.0, 30.0, nullptr).clone();
  cv::RNG rng(3);
  for (int i = static_cast<int>(f.total()) - 1; i > 0; --i) std::swap(f.data[i], f.data[rng.uniform(0, i + 1)]);
  const TrackResult r = s.tracker.Process(f);
  EXPECT_FALSE(r.valid) << "POI " << r.poi_mm;
  EXPECT_NE(r.reason.find("not an image"), std::string::npos) << r.reason;
}

TEST(Tracker, AProbeJumpIsCaughtAndReacquired) {
  Scene s;
  ASSERT_TRUE(s.Track(26.0, 30.0).valid);
  ASSERT_TRUE(s.Track(26.0, 30.0).valid);
  // The probe moves: the whole scene is 8 mm further along the axis in one frame.
  TrackResult r = s.Track(34.0, 38.0);
  if (r.valid) {
    // Either tracked (within its ROI) correctly, or refused; never silently wrong.
    EXPECT_NEAR(r.poi_mm, 38.0, 0.3);
  } else {
    EXPECT_FALSE(r.reason.empty());
    r = s.Track(34.0, 38.0);
    ASSERT_TRUE(r.valid) << r.reason;
    EXPECT_TRUE(r.reacquired);
    EXPECT_NEAR(r.poi_mm, 38.0, 0.3);
  }
}

TEST(ImageBench, MeetsAccuracyOnTheDefaultScenario) {
  // 10 s of the paper scenario at 34 Hz with contact frames: POI and tip within 0.2 mm MAE.
  const sim::Scenario sc = sim::LoadScenario("bowthorpe2016-us", testing::ConfigDir(), {"duration_s=10"});
  const bench::ImageReport r = bench::RunImageBench(sc, TrackerConfig{});
  EXPECT_GT(r.frames, 300);
  EXPECT_GT(r.contact_frames, 0);
  EXPECT_EQ(r.invalid_frames, 0);
  EXPECT_LT(r.poi.mae, 0.2);
  EXPECT_LT(r.tip.mae, 0.2);
  EXPECT_LT(r.poi_contact.mae, 0.2);
}

}  // namespace
}  // namespace beatsync::imaging
