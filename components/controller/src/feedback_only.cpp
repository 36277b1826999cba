#include "beatsync/controller/feedback_only.hpp"

namespace beatsync::control {

void FeedbackOnlyReference::Add(double t_s, double poi) {
  if (!window_.empty() && t_s < window_.back().first) return;  // out of order: the newer ones rule
  // A monotone deque: every entry is smaller than the ones after it, so the front is the minimum.
  while (!window_.empty() && window_.back().second >= poi) window_.pop_back();
  window_.emplace_back(t_s, poi);
  while (window_.front().first <= t_s - window_s_) window_.pop_front();
}

std::optional<double> FeedbackOnlyReference::Held() const {
  if (window_.empty()) return std::nullopt;
  return window_.front().second;
}

}  // namespace beatsync::control
