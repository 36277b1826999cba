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

struct SequenceCount {
  std::uint64_t first = 0, last = 0, received = 0;
  void Add(std::uint64_t seq) {
    if (received == 0) first = last = seq;
    first = std::min(first, seq);
    last = std::max(last, seq);
    ++received;
  }
  std::uint64_t lost() const { return received == 0 ? 0 : (last - first + 1) - received; }
};

// By (topic, writer's source_id).
using SequenceCounts = std::map<std::pair<std::string, std::string>, SequenceCount>;

}  // namespace beatsync::recorder
