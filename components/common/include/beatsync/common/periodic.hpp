// The ticks a periodic node works at: t_k = k dt on the run clock (the same instants in every
// node of a run: the robot's states, the predictor's and the surgeon's samples), k a multiple
// of `every`, each served `lead_s` before its time. A tick missed by more than its period is
// skipped, never run in a burst. Pure: the node sleeps until wake_s() itself.
#pragma once

#include <algorithm>
#include <cmath>

namespace beatsync {

class TickSchedule {
 public:
  // dt_s: the tick spacing; every: serve every n-th tick; lead_s: serve each this early.
  TickSchedule(double dt_s, long every = 1, double lead_s = 0.0) : dt_(dt_s), every_(std::max(1L, every)), lead_(lead_s) {}

  // The first tick served: the first at or after now + lead (never before t = 0).
  void Start(double now_s) {
    const long k = std::max(0L, static_cast<long>(std::ceil((now_s + lead_) / dt_)));
    k_ = (k + every_ - 1) / every_ * every_;
  }
  // After serving the current tick, at now_s: the next one, past any that are already late.
  void Next(double now_s) {
    const long due = static_cast<long>(std::floor((now_s + lead_) / dt_)) / every_ * every_;
    skipped_ += std::max(0L, (due - (k_ + every_)) / every_);
    k_ = std::max(k_ + every_, due);
  }
  long k() const { return k_; }
  double t_s() const { return static_cast<double>(k_) * dt_; }   // the tick's time
  double wake_s() const { return t_s() - lead_; }                 // when to serve it
  double dt_s() const { return dt_; }
  long every() const { return every_; }
  long skipped() const { return skipped_; }                       // ticks skipped as late

 private:
  double dt_;
  long every_;
  double lead_;
  long k_ = 0;
  long skipped_ = 0;
};

}  // namespace beatsync
