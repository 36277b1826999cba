#include "beatsync/recorder/stamp_correction.hpp"

#include <algorithm>
#include <sstream>

#include "beatsync/common/error.hpp"

namespace beatsync::recorder {

StampCorrection::StampCorrection(const SqliteReader& db) {
  std::string recorder;
  if (db.HasTable("run"))
    db.Query("SELECT key, value FROM run WHERE key IN ('recorder', 'host')", [&](const std::vector<Value>& v) {
      (AsText(v[0]) == "host" ? recorder_host_ : recorder) = AsText(v[1]);
    });
  if (recorder_host_.empty() || !db.HasTable("health")) return;
  if (!db.HasColumn("health", "clock_offsets")) return;  // a recording from before the clock sync
  db.Query("SELECT node, host FROM health WHERE host != '' GROUP BY node, host",
           [&](const std::vector<Value>& v) { host_of_[AsText(v[0])] = AsText(v[1]); });
  // The recorder's own estimates, from its health samples' clock_offsets
  // ("HOST OFFSET_NS DELAY_NS EXCHANGES;...": recorder/topics.hpp).
  std::string quoted;
  for (char c : recorder) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  db.Query("SELECT stamp_acquired_ns, clock_offsets FROM health WHERE node = '" + quoted + "' AND clock_offsets != '' "
           "ORDER BY stamp_acquired_ns",
           [&](const std::vector<Value>& v) {
             std::istringstream entries(AsText(v[1]));
             for (std::string entry; std::getline(entries, entry, ';');) {
               std::istringstream fields(entry);
               std::string host;
               long long offset = 0;
               if (!(fields >> host >> offset))
                 throw InputError(db.path() + ": table health, node '" + recorder + "': clock_offsets entry '" + entry +
                                  "' is not HOST OFFSET_NS DELAY_NS EXCHANGES");
               if (host != recorder_host_) offsets_[host].push_back({AsInt(v[0]), offset});
             }
           });
}

std::string StampCorrection::HostOf(const std::string& source_id) const {
  const auto it = host_of_.find(source_id);
  return it == host_of_.end() ? "" : it->second;
}

std::int64_t StampCorrection::OffsetNs(const std::string& source_id, std::int64_t at_ns) const {
  const auto h = host_of_.find(source_id);
  if (h == host_of_.end() || h->second == recorder_host_) return 0;
  const auto o = offsets_.find(h->second);
  if (o == offsets_.end() || o->second.empty()) return 0;
  const auto& v = o->second;
  auto it = std::upper_bound(v.begin(), v.end(), at_ns, [](std::int64_t t, const auto& e) { return t < e.first; });
  return it == v.begin() ? v.front().second : std::prev(it)->second;
}

std::map<std::string, std::pair<std::int64_t, std::size_t>> StampCorrection::MedianOffsets() const {
  std::map<std::string, std::pair<std::int64_t, std::size_t>> out;
  for (const auto& [host, v] : offsets_) {
    std::vector<std::int64_t> o;
    for (const auto& e : v) o.push_back(e.second);
    std::nth_element(o.begin(), o.begin() + static_cast<std::ptrdiff_t>(o.size() / 2), o.end());
    out[host] = {o[o.size() / 2], o.size()};
  }
  return out;
}

}  // namespace beatsync::recorder
