// The samples a reader lost, per writer, from the sequence numbers in their headers (every
// writer numbers its samples from 0, SampleHeader.seq): what arrived between the first and the
// last seen, and what is missing in between. Samples before the first one seen (a reader that
// matched late) are not counted lost.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <utility>

namespace beatsync::recorder {

// A writer that starts again (its node restarted) numbers from 0 again: a sequence number far
// below the last one opens a new run of that writer, and the losses of each run add up.
struct SequenceCount {
  static constexpr std::uint64_t kRestartGap = 64;  // further back than this: a restart, not a late sample
  std::uint64_t first = 0, last = 0, received = 0;  // the current run
  std::uint64_t lost_before = 0, received_before = 0;  // in the runs before it
  int restarts = 0;
  void Add(std::uint64_t seq) {
    if (received > 0 && seq + kRestartGap < last) {
      lost_before += RunLost();
      received_before += received;
      ++restarts;
      received = 0;
    }
    if (received == 0) first = last = seq;
    first = std::min(first, seq);
    last = std::max(last, seq);
    ++received;
  }
  std::uint64_t lost() const { return lost_before + RunLost(); }
  std::uint64_t total_received() const { return received_before + received; }

 private:
  std::uint64_t RunLost() const {
    const std::uint64_t span = received == 0 ? 0 : last - first + 1;
    return span > received ? span - received : 0;  // a duplicate is not a negative loss
  }
};

// By (topic, writer's source_id).
using SequenceCounts = std::map<std::pair<std::string, std::string>, SequenceCount>;

}  // namespace beatsync::recorder
