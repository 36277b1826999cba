// The offset between this host's system clock and another host's, from request/reply
// exchanges carrying NTP's four stamps (RFC 5905 sec. 8):
//   t1  the request leaves (our clock)      t2  it arrives (their clock)
//   t3  the reply leaves (their clock)      t4  it arrives (our clock)
//   offset = ((t2 - t1) + (t3 - t4)) / 2    (their clock minus ours)
//   delay  = (t4 - t1) - (t3 - t2)          (the round trip on the wire)
// An exchange delayed on one way only (a preempted sender, a repaired packet) biases its offset
// by half that delay; so the estimate is the median offset of the quicker half of the last
// `window` exchanges, and exchanges slower than max_delay_ns are not used at all.
// Pure: stamps in, estimate out.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

namespace beatsync {

struct ClockExchange {
  std::int64_t t1_ns = 0;  // request sent, our clock
  std::int64_t t2_ns = 0;  // request received, their clock
  std::int64_t t3_ns = 0;  // reply sent, their clock
  std::int64_t t4_ns = 0;  // reply received, our clock
  std::int64_t OffsetNs() const { return ((t2_ns - t1_ns) + (t3_ns - t4_ns)) / 2; }
  std::int64_t DelayNs() const { return (t4_ns - t1_ns) - (t3_ns - t2_ns); }
};

struct ClockOffsetOptions {
  int window = 16;                        // exchanges kept, newest last
  double keep_fraction = 0.5;             // the quickest this fraction of them give the median
  std::int64_t max_delay_ns = 50'000'000; // an exchange with a longer round trip is dropped, ns
  // Empty when valid, else what is wrong (the key and the value).
  std::string Validate() const;
};

struct ClockOffsetEstimate {
  std::int64_t offset_ns = 0;  // their clock minus ours
  std::int64_t delay_ns = 0;   // the largest round trip among the exchanges used
  int exchanges = 0;           // how many exchanges the median was taken over
};

class ClockOffsetEstimator {
 public:
  explicit ClockOffsetEstimator(ClockOffsetOptions options = {});
  // False (and nothing kept) for an exchange that is inconsistent (t4 before t1, t3 before t2,
  // a negative round trip) or slower than max_delay_ns.
  bool Add(const ClockExchange& e);
  // None until an exchange has been kept.
  std::optional<ClockOffsetEstimate> Estimate() const;
  int rejected() const { return rejected_; }

 private:
  ClockOffsetOptions options_;
  std::deque<ClockExchange> window_;
  int rejected_ = 0;
};

}  // namespace beatsync
