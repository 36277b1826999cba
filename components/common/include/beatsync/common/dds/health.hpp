// Every node's health sample on `health` (2 Hz, keyed by node): status, CPU and memory use,
// its host, and a detail line. Its own thread; the node sets status and detail when they
// change. It also runs the node's clock sync (clock_sync.hpp): every node answers the other
// hosts' clock requests, and converts another host's stamps through clocks().
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/clock_sync.hpp"
#include "beatsync/common/dds/participant.hpp"

namespace beatsync::dds {

enum class NodeStatus { kStarting, kOk, kDegraded, kFailed, kStopping };

class HealthPublisher {
 public:
  HealthPublisher(Participant& participant, const std::string& node_name, double rate_hz = 2.0,
                  ClockSyncOptions clock_sync = {});
  ~HealthPublisher();  // publishes STOPPING once, then stops
  HealthPublisher(const HealthPublisher&) = delete;
  HealthPublisher& operator=(const HealthPublisher&) = delete;
  void Set(NodeStatus status, const std::string& detail = "");
  // CPU use of this process since the last sample, % of one core.
  double last_cpu_percent() const { return cpu_percent_.load(); }
  // The node's offsets to the other hosts' clocks.
  const ClockSync& clocks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<double> cpu_percent_{0};
};

}  // namespace beatsync::dds
