// What the console does with a message for a client that reads slower than the system writes:
// a bounded send queue per client. Data (a channel's samples) is dropped once the client's
// queue holds `drop_data_above_bytes`; the protocol's own messages (serverInfo, advertise,
// status) are kept, and a client whose queue passes `disconnect_above_bytes` anyway is dropped.
// A stalled or vanished browser costs the console at most those bytes, and the loop nothing.
#pragma once

#include <cstddef>
#include <cstdint>

namespace beatsync::console {

struct SendLimits {
  std::size_t drop_data_above_bytes = 2u << 20;   // data is dropped while the queue holds this much
  std::size_t disconnect_above_bytes = 8u << 20;  // beyond this the client is dropped
};

enum class SendDecision { kSend, kDrop, kDisconnect };

// One message of `size` bytes for a client whose queue holds `queued` bytes.
SendDecision DecideSend(std::size_t queued, std::size_t size, bool is_data, const SendLimits& limits);

// At most `max_rate_hz` messages a second on one channel (0: every one): a 1 kHz stream is
// decimated for a view that redraws at 60 Hz. Explicit time, steady clock ns.
class Decimator {
 public:
  explicit Decimator(double max_rate_hz = 0.0);
  // Whether a sample at `now_ns` goes out (taking its slot).
  bool Admit(std::int64_t now_ns);
  // Whether it would, without taking the slot.
  bool WouldAdmit(std::int64_t now_ns) const { return min_interval_ns_ == 0 || first_ || now_ns >= next_ns_; }

 private:
  std::int64_t min_interval_ns_ = 0;
  std::int64_t next_ns_ = 0;
  bool first_ = true;
};

}  // namespace beatsync::console
