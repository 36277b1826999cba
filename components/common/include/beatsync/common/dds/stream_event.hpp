// QoS events (deadline missed, liveliness changed, matched) as values a node can act on.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace beatsync::dds {

enum class StreamEventKind {
  kDeadlineMissed,     // reader: no sample within the deadline; writer: did not write in time
  kLivelinessLost,     // reader: a matched writer stopped asserting liveliness
  kLivelinessGained,   // reader: a writer became alive (again)
  kMatched,            // a remote endpoint matched this one
  kUnmatched,          // a matched endpoint left
  kSampleLost,         // reader: samples the writer sent never arrived
  kIncompatibleQos,    // an endpoint on the topic has QoS this one cannot match
  kWriteRefused,       // writer: Fast DDS refused a sample; it is numbered (header.seq) and lost
};

const char* ToString(StreamEventKind kind);

struct StreamEvent {
  StreamEventKind kind{};
  std::string topic;
  bool on_reader = true;          // reader or writer side
  std::int64_t steady_ns = 0;     // CLOCK_MONOTONIC when the event was raised
  std::int32_t total_count = 0;   // cumulative count of this kind on this endpoint
  std::int32_t count_change = 0;  // change since the last event of this kind
  std::int32_t alive_count = 0;   // reader: writers currently alive
  std::int32_t matched_count = 0; // endpoints currently matched

  std::string Describe() const;
};

using StreamEventCallback = std::function<void(const StreamEvent&)>;

// A thread-safe queue for nodes that poll events from their own loop instead of a callback.
class StreamEventQueue {
 public:
  void Push(const StreamEvent& e);
  std::vector<StreamEvent> Drain();
  StreamEventCallback Callback() {
    return [this](const StreamEvent& e) { Push(e); };
  }

 private:
  std::mutex mutex_;
  std::deque<StreamEvent> events_;
};

}  // namespace beatsync::dds
