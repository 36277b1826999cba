// A recording built by hand, as the recorder writes one: each topic's table through the
// recorder's own binding (beatsync/recorder/topics.hpp), the recorder's own tables through
// recorder_tables.hpp. For the tests of what reads recordings (the run report, the drill judge).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "beatsync/recorder/recorder_tables.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "beatsync/recorder/topics.hpp"

namespace beatsync::testing {

class SyntheticRecording {
 public:
  // A new file `name` in the test's temporary folder; run time 0 is `epoch_ns` (system clock).
  explicit SyntheticRecording(const std::string& name, std::int64_t epoch_ns = 1'000'000'000'000);
  ~SyntheticRecording();
  SyntheticRecording(const SyntheticRecording&) = delete;
  SyntheticRecording& operator=(const SyntheticRecording&) = delete;

  // Run time t_s as a system-clock stamp.
  std::int64_t Ns(double t_s) const { return epoch_ns_ + static_cast<std::int64_t>(t_s * 1e9 + (t_s >= 0 ? 0.5 : -0.5)); }

  // One sample of `topic` from `source`, acquired at t_s, published 50 us and received by the
  // recorder 100 us later; its header.seq counts per topic and source from 0.
  template <typename PubSubT>
  void Add(const recorder::TopicBinding<PubSubT>& topic, typename PubSubT::type sample, const std::string& source,
           double t_s) {
    const std::int64_t acquired = Ns(t_s);
    sample.header().stamp_acquired_ns(acquired);
    sample.header().stamp_published_ns(acquired + 50'000);
    sample.header().seq(seqs_[{topic.topic, source}]++);
    sample.header().source_id(source);
    store_->Enqueue({Table(topic.table(), topic.Columns()), topic.Values(sample, acquired + 100'000)});
  }
  // A row of the run table.
  void Run(const std::string& key, const std::string& value);
  // A host stall found by the recorder's probe: the tick due at t_s came `late_ms` late.
  void HostStall(double t_s, double late_ms);
  // A QoS event on one of the recorder's readers (side "reader") or a writer's ("writer").
  void Event(const std::string& topic, double t_s, const std::string& kind, const std::string& side = "reader");
  // Samples of `topic` from `source` that never reached the recorder (topic_stats' lost).
  void Lost(const std::string& topic, const std::string& source, std::int64_t lost) { lost_[{topic, source}] += lost; }
  // Writes topic_stats and closes the file; its path.
  std::string Finish();

 private:
  int Table(const std::string& name, const std::vector<recorder::Column>& columns);
  std::string path_;
  std::int64_t epoch_ns_;
  std::unique_ptr<recorder::SqliteStore> store_;
  std::map<std::string, int> tables_;
  std::map<std::pair<std::string, std::string>, std::uint64_t> seqs_;
  std::map<std::pair<std::string, std::string>, std::int64_t> lost_;
};

}  // namespace beatsync::testing
