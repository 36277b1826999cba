// The simulated world's events on the run clock, as the simulator node serves them: what comes
// next (the truth sample, the ECG block, a frame's acquisition, a frame's release), and the
// queue of frames between their acquisition and their release. Pure: explicit times, no
// threads; the node sleeps until the next event and renders frames on a thread of its own.
#pragma once

#include <deque>
#include <limits>
#include <memory>
#include <utility>

namespace beatsync::sim {

enum class SimEvent { kTruth, kEcgBlock, kAcquisition, kRelease, kEnd };

struct SimEventTimes {
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  double truth = kNever;        // the next sim/truth sample
  double ecg_block = kNever;    // the end of the next ECG block (kNever: no ECG published)
  double acquisition = kNever;  // the scanner's next frame
  double release = kNever;      // the next frame or measurement due out
};

// The earliest event and its time; ties go truth, ECG block, acquisition, release (the order a
// frame's truth and its ECG come out in). At or past end_s: kEnd.
std::pair<SimEvent, double> NextEvent(const SimEventTimes& times, double end_s);

// Frames between acquisition and release, each rendered (by whoever renders) before it goes
// out. A scanner delivers frames in sequence even with a jittered delay: a frame is never
// released before the one acquired before it.
template <typename Frame>
class FrameQueue {
 public:
  struct Job {
    double t_acq_s = 0, t_release_s = 0, tip_mm = 0, poi_mm = 0;
    bool rendered = false;
    Frame frame{};
  };

  void Add(double t_acq_s, double t_release_s, double tip_mm, double poi_mm) {
    if (!jobs_.empty()) t_release_s = std::max(t_release_s, jobs_.back()->t_release_s);
    auto j = std::make_shared<Job>();
    j->t_acq_s = t_acq_s;
    j->t_release_s = t_release_s;
    j->tip_mm = tip_mm;
    j->poi_mm = poi_mm;
    jobs_.push_back(std::move(j));
  }
  // The next release time (rendered or not), or SimEventTimes::kNever.
  double NextRelease() const { return jobs_.empty() ? SimEventTimes::kNever : jobs_.front()->t_release_s; }
  // The oldest frame not rendered yet, or null.
  std::shared_ptr<Job> NextToRender() const {
    for (const auto& j : jobs_)
      if (!j->rendered) return j;
    return nullptr;
  }
  // The first frame if it is due at now_s and rendered; *waiting_for_render says it is due but
  // not rendered yet.
  std::shared_ptr<Job> TakeDue(double now_s, bool* waiting_for_render) {
    *waiting_for_render = false;
    if (jobs_.empty() || jobs_.front()->t_release_s > now_s) return nullptr;
    if (!jobs_.front()->rendered) {
      *waiting_for_render = true;
      return nullptr;
    }
    auto j = jobs_.front();
    jobs_.pop_front();
    return j;
  }
  std::size_t size() const { return jobs_.size(); }

 private:
  std::deque<std::shared_ptr<Job>> jobs_;
};

}  // namespace beatsync::sim
