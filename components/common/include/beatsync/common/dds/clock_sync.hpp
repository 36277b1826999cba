// Every node's view of the other hosts' system clocks. Nodes of one host share its clock; a
// stamp written on another host (the imaging cart's, read on the robot cart) is on that
// host's clock, which may disagree with ours by more than the loop's latencies.
//
// A node learns each other node's host from its health samples (NotePeer). Once it has read a
// stamp of another host's node, it asks twice a second (clock/request, NTP's t1) one node of
// that host, in turn; that node answers at once (clock/reply: t1, its t2 on arrival, its t3 on
// leaving); the asker stamps t4 on the reply's arrival and keeps one ClockOffsetEstimator per
// host (beatsync/common/clock_offset.hpp); its health sample carries the estimates. Nodes
// of one host never ask each other (the offset between them is 0 by construction), so a
// one-host system exchanges nothing.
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
  double request_rate_hz = 2.0;      // clock/request per other host per second
  ClockOffsetOptions estimator;      // the window and the exchanges it keeps
  bool measure_every_host = false;   // ask every other host, not only those whose stamps it read (the recorder)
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
  // A node of the system and its host (from its health samples).
  void NotePeer(const std::string& node, const std::string& host);
  // The offset of `source_id`'s clock to this node's (theirs minus ours), ns. 0 for a node of
  // this host, and for one whose host is not known yet or has no estimate yet (counted in
  // uncorrected_samples(); the first of a known other host's is logged). A node of another
  // host asked about is measured from then on.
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
  // Samples of other nodes converted while their host was unknown or had no estimate yet.
  std::uint64_t uncorrected_samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace beatsync::dds
