// Per-node health as the console sees it: each node's own health samples (status, CPU,
// memory), whether they still come (liveliness: one within `health_lease_s`), and for every
// topic the node writes, its rate, its latency to the console (reception minus the writer's
// publication stamp) and its deadline misses (a gap between two of its samples longer than the
// topic's deadline, or no sample for that long now). Explicit time, no DDS.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <map>
#include <string>

namespace beatsync::console {

struct NodeHealthOptions {
  double health_lease_s = 1.5;  // a node with no health sample for this long is not alive (it publishes at 2 Hz)
  double window_s = 2.0;        // rates and latencies over the last this many seconds
};

class NodeHealthTable {
 public:
  // `deadlines_s`: each topic's deadline (its QoS profile's), s; a topic without one has no misses.
  NodeHealthTable(std::map<std::string, double> deadlines_s, NodeHealthOptions options = {});

  void OnHealth(const std::string& node, const std::string& status, double cpu_percent, std::uint64_t rss_kb,
                const std::string& host, std::int64_t now_ns);
  // A sample of `topic` from `source` (its header's source_id), published at `published_ns`
  // (the writer's system clock), received at `received_ns` (ours); `now_ns` steady.
  void OnSample(const std::string& topic, const std::string& source, std::int64_t published_ns,
                std::int64_t received_ns, std::int64_t now_ns);

  // {"nodes": [{"node", "status", "alive", "health_age_s", "cpu_percent", "rss_kb", "host",
  //   "topics": [{"topic", "rate_hz", "latency_ms_p50", "latency_ms_max", "deadline_misses", "stale"}]}]}
  nlohmann::json Summary(std::int64_t now_ns) const;

  std::uint64_t deadline_misses(const std::string& node, const std::string& topic) const;

 private:
  struct Stream {
    bool seen = false;
    std::int64_t last_ns = 0;            // steady, of its last sample
    std::uint64_t misses = 0;
    std::deque<std::pair<std::int64_t, double>> recent;  // (steady ns, latency ms) within the window
  };
  struct Node {
    std::string status = "UNKNOWN";
    double cpu_percent = 0.0;
    std::uint64_t rss_kb = 0;
    std::string host;
    bool has_health = false;
    std::int64_t last_health_ns = 0;
    std::map<std::string, Stream> topics;
  };
  void Trim(Stream& s, std::int64_t now_ns) const;

  std::map<std::string, double> deadlines_s_;
  NodeHealthOptions options_;
  std::map<std::string, Node> nodes_;
};

}  // namespace beatsync::console
