#include "beatsync/common/dds/stream_event.hpp"

namespace beatsync::dds {

const char* ToString(StreamEventKind kind) {
  switch (kind) {
    case StreamEventKind::kDeadlineMissed: return "deadline_missed";
    case StreamEventKind::kLivelinessLost: return "liveliness_lost";
    case StreamEventKind::kLivelinessGained: return "liveliness_gained";
    case StreamEventKind::kMatched: return "matched";
    case StreamEventKind::kUnmatched: return "unmatched";
    case StreamEventKind::kSampleLost: return "sample_lost";
    case StreamEventKind::kIncompatibleQos: return "incompatible_qos";
    case StreamEventKind::kWriteRefused: return "write_refused";
  }
  return "unknown";
}

std::string StreamEvent::Describe() const {
  return std::string(ToString(kind)) + " on " + topic + (on_reader ? " (reader" : " (writer") +
         ", total " + std::to_string(total_count) + ", alive " + std::to_string(alive_count) +
         ", matched " + std::to_string(matched_count) + ")";
}

void StreamEventQueue::Push(const StreamEvent& e) {
  std::lock_guard<std::mutex> lock(mutex_);
  events_.push_back(e);
}

std::vector<StreamEvent> StreamEventQueue::Drain() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<StreamEvent> out(events_.begin(), events_.end());
  events_.clear();
  return out;
}

}  // namespace beatsync::dds
