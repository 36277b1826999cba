// A recording's stamps on the recorder's clock. A sample written on another host carries that
// host's clock; the recorder's own clock-offset estimates (its health samples' clock_offsets)
// say by how much it differs, and table health says which host each writer is on. A writer of the recorder's host, or of a recording without those tables (one host,
// or a recording older than them), is taken as it is.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "beatsync/recorder/sqlite_store.hpp"

namespace beatsync::recorder {

class StampCorrection {
 public:
  explicit StampCorrection(const SqliteReader& db);
  // The recorder's host (table run, key host; empty in a recording without it).
  const std::string& recorder_host() const { return recorder_host_; }
  // `source_id`'s host as its health samples said (empty: unknown).
  std::string HostOf(const std::string& source_id) const;
  // The offset of `source_id`'s clock to the recorder's at recorder time `at_ns` (the newest
  // estimate by then, else the first), ns; 0 for the recorder's host and unknown writers.
  std::int64_t OffsetNs(const std::string& source_id, std::int64_t at_ns) const;
  std::int64_t ToRecorderNs(const std::string& source_id, std::int64_t stamp_ns) const {
    return stamp_ns - OffsetNs(source_id, stamp_ns);
  }
  // Per other host: its estimates' median over the run (ns) and how many there were.
  std::map<std::string, std::pair<std::int64_t, std::size_t>> MedianOffsets() const;

 private:
  std::string recorder_host_;
  std::map<std::string, std::string> host_of_;
  // Per other host: (recorder time, offset) in time order.
  std::map<std::string, std::vector<std::pair<std::int64_t, std::int64_t>>> offsets_;
};

}  // namespace beatsync::recorder
