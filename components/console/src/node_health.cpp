#include "beatsync/console/node_health.hpp"

#include <algorithm>
#include <vector>

namespace beatsync::console {

using nlohmann::json;

NodeHealthTable::NodeHealthTable(std::map<std::string, double> deadlines_s, NodeHealthOptions options)
    : deadlines_s_(std::move(deadlines_s)), options_(options) {}

void NodeHealthTable::OnHealth(const std::string& node, const std::string& status, double cpu_percent,
                               std::uint64_t rss_kb, const std::string& host, std::int64_t now_ns) {
  Node& n = nodes_[node];
  n.status = status;
  n.cpu_percent = cpu_percent;
  n.rss_kb = rss_kb;
  n.host = host;
  n.last_health_ns = now_ns;
  n.has_health = true;
}

void NodeHealthTable::Trim(Stream& s, std::int64_t now_ns) const {
  const auto window_ns = static_cast<std::int64_t>(options_.window_s * 1e9);
  while (!s.recent.empty() && s.recent.front().first < now_ns - window_ns) s.recent.pop_front();
}

void NodeHealthTable::OnSample(const std::string& topic, const std::string& source, std::int64_t published_ns,
                               std::int64_t received_ns, std::int64_t now_ns) {
  Stream& s = nodes_[source].topics[topic];
  const auto d = deadlines_s_.find(topic);
  if (d != deadlines_s_.end() && s.seen && now_ns - s.last_ns > static_cast<std::int64_t>(d->second * 1e9))
    ++s.misses;
  s.last_ns = now_ns;
  s.seen = true;
  s.recent.emplace_back(now_ns, static_cast<double>(received_ns - published_ns) * 1e-6);
  Trim(s, now_ns);
}

std::uint64_t NodeHealthTable::deadline_misses(const std::string& node, const std::string& topic) const {
  const auto n = nodes_.find(node);
  if (n == nodes_.end()) return 0;
  const auto t = n->second.topics.find(topic);
  return t == n->second.topics.end() ? 0 : t->second.misses;
}

json NodeHealthTable::Summary(std::int64_t now_ns) const {
  json nodes = json::array();
  for (const auto& [name, n] : nodes_) {
    json topics = json::array();
    for (const auto& [topic, stream] : n.topics) {
      Stream s = stream;
      Trim(s, now_ns);
      std::vector<double> latencies;
      for (const auto& r : s.recent) latencies.push_back(r.second);
      std::sort(latencies.begin(), latencies.end());
      const auto d = deadlines_s_.find(topic);
      const bool stale = d != deadlines_s_.end() && now_ns - s.last_ns > static_cast<std::int64_t>(d->second * 1e9);
      topics.push_back({{"topic", topic},
                        {"rate_hz", static_cast<double>(s.recent.size()) / options_.window_s},
                        {"latency_ms_p50", latencies.empty() ? json(nullptr) : json(latencies[latencies.size() / 2])},
                        {"latency_ms_max", latencies.empty() ? json(nullptr) : json(latencies.back())},
                        {"deadline_misses", s.misses + (stale ? 1 : 0)},
                        {"stale", stale}});
    }
    const bool has_health = n.has_health;
    const double age_s = has_health ? static_cast<double>(now_ns - n.last_health_ns) * 1e-9 : -1.0;
    nodes.push_back({{"node", name},
                     {"status", n.status},
                     {"alive", has_health && age_s <= options_.health_lease_s},
                     {"health_age_s", has_health ? json(age_s) : json(nullptr)},
                     {"cpu_percent", n.cpu_percent},
                     {"rss_kb", n.rss_kb},
                     {"host", n.host},
                     {"topics", topics}});
  }
  return {{"nodes", nodes}};
}

}  // namespace beatsync::console
