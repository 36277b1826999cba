// Every node's view of the other hosts' system clocks. Nodes of one host share its clock; a
// stamp written on another host (the imaging cart's, read on the robot cart) is on that
// host's clock, which may disagree with ours by more than the loop's latencies.
//
// Twice a second the node asks (clock/request, NTP's t1); every node of another host answers
// at once (clock/reply: t1, its t2 on arrival, its t3 on leaving); the node stamps t4 on the
// reply's arrival and keeps one ClockOffsetEstimator per host (beatsync/common/clock_offset.hpp).
// It publishes each estimate on clock/offset. Nodes of the same host do not answer each
// other: the offset between them is 0 by construction, and a one-host system exchanges nothing
// but the requests. A node learns each other node's host from its requests.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/clock_offset.hpp"
#include "beatsync/common/dds/participant.hpp"

namespace beatsync::dds {

struct ClockSyncOptions {
  double request_rate_hz = 2.0;   // clock/request (and clock/offset) per second
  ClockOffsetOptions estimator;   // the window and the exchanges it keeps
};

// This process's host: $BEATSYNC_HOST (a cart's manifest sets it), else the machine's name.
std::string ThisHost();

class ClockSync {
 public:
  ClockSync(Participant& participant, const std::string& node_name, const Clock& clock, ClockSyncOptions options = {},
            std::string host = ThisHost());
  ~ClockSync();
  ClockSync(const ClockSync&) = delete;
  ClockSync& operator=(const ClockSync&) = delete;

  const std::string& host() const;
  // The offset of `source_id`'s clock to this node's (theirs minus ours), ns. 0 for a node of
  // this host, and for one whose host is not known yet or has no estimate yet (counted in
  // uncorrected_samples(); the first of a known other host's is logged).
  std::int64_t SourceOffsetNs(const std::string& source_id) const;
  // `stamp_ns` of `source_id`'s on this node's clock.
  std::int64_t ToLocalNs(const std::string& source_id, std::int64_t stamp_ns) const {
    return stamp_ns - SourceOffsetNs(source_id);
  }
  // The host of a node heard from (empty: none yet).
  std::string HostOf(const std::string& node) const;
  std::optional<ClockOffsetEstimate> OffsetToHost(const std::string& host) const;
  // Every other host's estimate, by host.
  std::map<std::string, ClockOffsetEstimate> Offsets() const;
  // Samples of another host's node converted before there was an estimate for that host.
  std::uint64_t uncorrected_samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace beatsync::dds
