// The POI tracker per 640x480 frame (tracking in its ROIs, and a re-acquisition with Hough).
//   build/bin/imaging_benchmark
#include <benchmark/benchmark.h>

#include <cmath>

#include "beatsync/imaging/tracker.hpp"
#include "beatsync/simulator/ultrasound.hpp"

namespace {

std::vector<cv::Mat> Frames(int n) {
  beatsync::sim::UltrasoundImager imager(beatsync::sim::UltrasoundConfig{}, 1);
  std::vector<cv::Mat> frames;
  for (int k = 0; k < n; ++k) {
    const double poi = 30.0 + 5.0 * std::sin(2 * M_PI * 1.07 * k / 34.0);
    beatsync::sim::FrameTruth t;
    frames.push_back(imager.Render(poi - 3.0 - 1.5 * std::sin(k * 0.05), poi, &t));
  }
  return frames;
}

void BM_TrackFrame(benchmark::State& state) {
  const auto frames = Frames(200);
  beatsync::imaging::PoiTracker tracker{beatsync::imaging::TrackerConfig{}};
  tracker.Process(frames[0]);
  std::size_t i = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracker.Process(frames[i]));
    i = i + 1 < frames.size() ? i + 1 : 1;
  }
}
BENCHMARK(BM_TrackFrame)->Unit(benchmark::kMillisecond);

void BM_AcquireFrame(benchmark::State& state) {
  const auto frames = Frames(20);
  std::size_t i = 0;
  for (auto _ : state) {
    beatsync::imaging::PoiTracker tracker{beatsync::imaging::TrackerConfig{}};
    benchmark::DoNotOptimize(tracker.Process(frames[i]));
    i = (i + 1) % frames.size();
  }
}
BENCHMARK(BM_AcquireFrame)->Unit(benchmark::kMillisecond);

void BM_RenderFrame(benchmark::State& state) {
  beatsync::sim::UltrasoundImager imager(beatsync::sim::UltrasoundConfig{}, 1);
  int k = 0;
  for (auto _ : state) {
    beatsync::sim::FrameTruth t;
    benchmark::DoNotOptimize(imager.Render(26.0 + 0.01 * (k % 100), 30.0, &t));
    ++k;
  }
}
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
