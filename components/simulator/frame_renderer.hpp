// The simulator node's render thread: B-mode frames rendered below the real-time loop that
// publishes the truth and the ECG, so that the synthesis (a few ms a frame) never delays it; the
// frames wait in a sim::FrameQueue until their release time.
#pragma once

#include <memory>
#include <semaphore>
#include <thread>

#include "beatsync/common/node.hpp"
#include "beatsync/common/pi_mutex.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/idl/ImagingPubSubTypes.h"
#include "beatsync/imaging/us_frame_image.hpp"
#include "beatsync/simulator/scenario.hpp"
#include "beatsync/simulator/schedule.hpp"
#include "beatsync/simulator/ultrasound.hpp"

namespace beatsync {

// Frames are rendered on a thread of their own below the loop (real-time render_priority in a
// real-time node, else normal scheduling), so the B-mode synthesis (a few ms a frame) never
// delays the truth and the ECG, and published at their release time (sim::FrameQueue holds them
// in between). At normal scheduling a node starting beside it (at kStartRtPriority) starved
// it: frames 250 ms late, and the monitor retracted (docs/results.md, "Failover drills").
class FrameRenderer {
 public:
  using Queue = sim::FrameQueue<idl::UsFrame>;
  // rt_priority: the renderer's real-time priority when the node runs real-time (0: normal).
  FrameRenderer(const sim::Scenario& sc, RunClock& run, int rt_priority)
      : sc_(sc), run_(run), imager_(sc.image, static_cast<std::uint64_t>(sc.seed)) {
    thread_ = std::thread([this, rt_priority] { Loop(rt_priority); });
  }
  ~FrameRenderer() {
    {
      std::lock_guard<PiMutex> lock(mutex_);
      stop_ = true;
    }
    submitted_.release();
    thread_.join();
  }
  void Submit(double t_acq, double t_release, double tip_mm, double poi_mm) {
    {
      std::lock_guard<PiMutex> lock(mutex_);
      queue_.Add(t_acq, t_release, tip_mm, poi_mm);
    }
    // A semaphore, not a condition variable: condition_variable_any's own mutex has no
    // priority inheritance, and this real-time thread blocked on it behind the normal-priority
    // renderer for 330 ms at the start of a run.
    submitted_.release();
  }
  double NextRelease() const {
    std::lock_guard<PiMutex> lock(mutex_);
    return queue_.NextRelease();
  }
  std::shared_ptr<Queue::Job> TakeDue(double now_s, bool* waiting_for_render) {
    std::lock_guard<PiMutex> lock(mutex_);
    return queue_.TakeDue(now_s, waiting_for_render);
  }

 private:
  void Loop(int rt_priority) {
    // Below the loop, so that a frame's synthesis (a few ms) never delays the truth and the ECG.
    UseBackgroundPriority(rt_priority);
    imager_.Render(0.0, sc_.image.poi_mean_mm, nullptr);  // first-frame set-up (speckle pool) before the run
    std::unique_lock<PiMutex> lock(mutex_);
    while (!stop_) {
      const std::shared_ptr<Queue::Job> job = queue_.NextToRender();
      if (!job) {
        lock.unlock();
        submitted_.acquire();
        lock.lock();
        continue;
      }
      lock.unlock();
      const cv::Mat image = imager_.Render(job->tip_mm, job->poi_mm, nullptr);
      idl::UsFrame& f = job->frame;
      f.header().stamp_acquired_ns(run_.ToSystemNs(job->t_acq_s));
      imaging::ToUsFrame(image, sc_.image.registration.mm_per_px, &f);
      lock.lock();
      job->rendered = true;
    }
  }

  const sim::Scenario& sc_;
  RunClock& run_;
  sim::UltrasoundImager imager_;
  mutable PiMutex mutex_;  // shared with the real-time publishing loop: priority inheritance
  std::counting_semaphore<1 << 20> submitted_{0};  // released once per job (and at stop)
  Queue queue_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace beatsync
