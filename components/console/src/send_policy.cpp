#include "beatsync/console/send_policy.hpp"

#include <cmath>

namespace beatsync::console {

SendDecision DecideSend(std::size_t queued, std::size_t size, bool is_data, const SendLimits& limits) {
  if (queued + size > limits.disconnect_above_bytes) return is_data ? SendDecision::kDrop : SendDecision::kDisconnect;
  if (is_data && queued + size > limits.drop_data_above_bytes) return SendDecision::kDrop;
  return SendDecision::kSend;
}

Decimator::Decimator(double max_rate_hz)
    : min_interval_ns_(max_rate_hz > 0.0 ? static_cast<std::int64_t>(std::llround(1e9 / max_rate_hz)) : 0) {}

bool Decimator::Admit(std::int64_t now_ns) {
  if (min_interval_ns_ == 0) return true;
  if (!first_ && now_ns < next_ns_) return false;
  // The next slot from the previous one, not from now: 100 Hz samples through a 60 Hz limit
  // come out at 50 Hz either way, but jittered arrivals do not lose a slot each.
  next_ns_ = (first_ || now_ns - next_ns_ > min_interval_ns_) ? now_ns + min_interval_ns_ : next_ns_ + min_interval_ns_;
  first_ = false;
  return true;
}

}  // namespace beatsync::console
