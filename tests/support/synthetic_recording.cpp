#include "synthetic_recording.hpp"

#include <filesystem>

#include "test_support.hpp"

namespace beatsync::testing {

SyntheticRecording::SyntheticRecording(const std::string& name, std::int64_t epoch_ns)
    : path_(WriteTempFile(name, "")), epoch_ns_(epoch_ns) {
  std::filesystem::remove(path_);
  store_ = std::make_unique<recorder::SqliteStore>(path_);
  Run("epoch_ns", std::to_string(epoch_ns_));
}

SyntheticRecording::~SyntheticRecording() = default;

int SyntheticRecording::Table(const std::string& name, const std::vector<recorder::Column>& columns) {
  auto it = tables_.find(name);
  if (it == tables_.end()) it = tables_.emplace(name, store_->AddTable(name, columns)).first;
  return it->second;
}

void SyntheticRecording::Run(const std::string& key, const std::string& value) {
  store_->Enqueue({Table(recorder::kRunTable, recorder::RunColumns()), {key, value}});
}

void SyntheticRecording::HostStall(double t_s, double late_ms) {
  store_->Enqueue({Table(recorder::kHostStallsTable, recorder::HostStallsColumns()), {Ns(t_s), late_ms, std::int64_t{0}}});
}

void SyntheticRecording::Event(const std::string& topic, double t_s, const std::string& kind, const std::string& side) {
  store_->Enqueue({Table(recorder::kEventsTable, recorder::EventsColumns()),
                   {Ns(t_s), Ns(t_s), topic, kind, side, std::int64_t{1}, std::int64_t{1}, std::int64_t{0}, std::int64_t{0}}});
}

std::string SyntheticRecording::Finish() {
  const int stats = Table(recorder::kTopicStatsTable, recorder::TopicStatsColumns());
  for (const auto& [key, next] : seqs_) {
    const auto lost = lost_.count(key) ? lost_.at(key) : 0;
    store_->Enqueue({stats, {key.first, key.second, static_cast<std::int64_t>(next) - lost, std::int64_t{0},
                             static_cast<std::int64_t>(next) - 1, lost}});
  }
  store_.reset();  // flushes and closes
  return path_;
}

}  // namespace beatsync::testing
