#include "beatsync/common/clock_offset.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace beatsync {

std::string ClockOffsetOptions::Validate() const {
  if (window < 1) return "window: " + std::to_string(window) + " must be at least 1";
  if (!(keep_fraction > 0.0 && keep_fraction <= 1.0)) return "keep_fraction: " + std::to_string(keep_fraction) + " must be in (0, 1]";
  if (max_delay_ns <= 0) return "max_delay_ns: " + std::to_string(max_delay_ns) + " must be positive";
  return "";
}

ClockOffsetEstimator::ClockOffsetEstimator(ClockOffsetOptions options) : options_(options) {
  const std::string error = options_.Validate();
  if (!error.empty()) throw std::invalid_argument("ClockOffsetOptions: " + error);
}

bool ClockOffsetEstimator::Add(const ClockExchange& e) {
  if (e.t4_ns < e.t1_ns || e.t3_ns < e.t2_ns || e.DelayNs() < 0 || e.DelayNs() > options_.max_delay_ns) {
    ++rejected_;
    return false;
  }
  window_.push_back(e);
  while (static_cast<int>(window_.size()) > options_.window) window_.pop_front();
  return true;
}

std::optional<ClockOffsetEstimate> ClockOffsetEstimator::Estimate() const {
  if (window_.empty()) return std::nullopt;
  std::vector<ClockExchange> quick(window_.begin(), window_.end());
  std::stable_sort(quick.begin(), quick.end(), [](const ClockExchange& a, const ClockExchange& b) { return a.DelayNs() < b.DelayNs(); });
  const auto kept = static_cast<std::size_t>(
      std::max(1.0, std::ceil(options_.keep_fraction * static_cast<double>(quick.size()))));
  quick.resize(kept);
  std::vector<std::int64_t> offsets;
  offsets.reserve(kept);
  for (const auto& e : quick) offsets.push_back(e.OffsetNs());
  std::sort(offsets.begin(), offsets.end());
  ClockOffsetEstimate out;
  const std::size_t n = offsets.size();
  // The median; of an even count, the mean of the middle two.
  out.offset_ns = n % 2 == 1 ? offsets[n / 2] : offsets[n / 2 - 1] + (offsets[n / 2] - offsets[n / 2 - 1]) / 2;
  out.delay_ns = quick.back().DelayNs();
  out.exchanges = static_cast<int>(n);
  return out;
}

}  // namespace beatsync
