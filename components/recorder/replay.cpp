// beatsync-replay: plays a recording back onto DDS, each sample at its recorded reception time,
// at 1x or faster, every topic from one writer of the recorded type. By default the stamps are
// moved to now (t' = epoch' + (t - epoch) / speed, for the header's stamp_acquired_ns and every
// *_ns field of the type), so nodes downstream see a run that is happening; --keep-stamps
// leaves them as recorded. Rate fields (e.g. ecg/samples' sample_rate_hz) are not rescaled.
// --wait-for-readers N holds the first sample until every topic has N matched readers (a
// recorder that has just started can take seconds to match), then plays the timeline from then.
#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <thread>
#include <queue>
#include <set>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/recorder/sqlite_store.hpp"
#include "beatsync/recorder/topics.hpp"
#include "beatsync/idl/topics.hpp"

namespace beatsync {
namespace {

struct ReplayOptions {
  std::string input;
  double speed = 1.0;
  std::vector<std::string> topics, exclude;
  bool keep_stamps = false;
  int wait_for_readers = 0;         // playback starts once every topic has this many readers (0: at once)
  double wait_for_readers_s = 10.0;  // ... or after this long, whichever comes first
};

// One recorded topic: its cursor over (reception_ns, cdr) and a writer.
struct Track {
  std::string topic;
  std::unique_ptr<recorder::SqliteCursor> cursor;
  std::function<void(const recorder::Blob&, const std::function<std::int64_t(std::int64_t)>&)> publish;
  std::function<int()> matched;  // readers matched to its writer
  std::int64_t next_ns = 0;
  recorder::Blob next_cdr;
  std::uint64_t published = 0;
  bool Advance() {
    std::vector<recorder::Value> row;
    if (!cursor->Next(&row)) return false;
    next_ns = std::get<std::int64_t>(row[0]);
    next_cdr = std::get<recorder::Blob>(row[1]);
    return true;
  }
};

int Run(const NodeOptions& node, const ReplayOptions& o) {
  recorder::SqliteReader db(o.input);
  if (!db.HasTable("run")) throw InputError(o.input + ": no table 'run': not a beatsync recording");
  std::int64_t old_epoch = 0;
  db.Query("SELECT value FROM run WHERE key = 'epoch_ns'",
           [&](const std::vector<recorder::Value>& r) { old_epoch = std::stoll(std::get<std::string>(r[0])); });
  if (old_epoch == 0) throw InputError(o.input + ": table 'run' has no epoch_ns");
  const auto all = recorder::AllTopics();
  for (const auto& list : {o.topics, o.exclude})
    for (const auto& t : list)
      if (std::find(all.begin(), all.end(), t) == all.end()) throw InputError("--topics/--exclude: '" + t + "' is not a topic of the system");

  RealClock clock;
  RunClock run(clock);
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  // Playback starts at run time start_s (0, or later after waiting for readers).
  double start_s = 0.0;
  const double speed = o.speed;
  const std::function<std::int64_t(std::int64_t)> map = [&](std::int64_t t) {
    if (o.keep_stamps || t == 0) return t;
    return run.ToSystemNs(start_s) + static_cast<std::int64_t>(static_cast<double>(t - old_epoch) / speed);
  };
  std::vector<std::unique_ptr<Track>> tracks;
  std::vector<std::shared_ptr<void>> writers;
  recorder::ForEachTopic([&](auto binding) {
    using Binding = decltype(binding);
    const std::string topic = binding.topic;
    if (!o.topics.empty() && std::find(o.topics.begin(), o.topics.end(), topic) == o.topics.end()) return;
    if (std::find(o.exclude.begin(), o.exclude.end(), topic) != o.exclude.end()) return;
    if (topic == topics::kRobotCommand.name && o.topics.empty()) return;  // replaying commands drives a robot: only on request
    if (!db.HasTable(binding.table())) return;
    auto writer = std::make_shared<dds::Writer<typename Binding::PubSub>>(
        *participant, topic, clock, dds::WriterOptions{node.name, topic == topics::kRobotCommand.name ? topics::kRobotCommandPrimaryProfile : "", {}});
    writers.push_back(writer);
    auto t = std::make_unique<Track>();
    t->topic = topic;
    t->cursor = db.Open("SELECT reception_ns, cdr FROM \"" + binding.table() + "\" ORDER BY reception_ns");
    t->matched = [writer] { return writer->matched(); };
    t->publish = [writer, binding, topic, path = o.input](const recorder::Blob& cdr, const std::function<std::int64_t(std::int64_t)>& m) {
      typename Binding::Sample s;
      Binding::Deserialize(cdr, &s, path + ": " + binding.table());
      binding.Retime(s, m);
      writer->Write(s);
    };
    if (t->Advance()) tracks.push_back(std::move(t));
  });
  if (tracks.empty()) throw InputError(o.input + ": none of the requested topics is in the recording");
  if (o.wait_for_readers > 0) {
    // A recorder or node that has just started can take seconds to match: hold the first
    // sample until every topic has its readers, then play the whole timeline from then.
    auto short_of = [&] {
      std::string topics;
      for (const auto& t : tracks)
        if (t->matched() < o.wait_for_readers)
          topics += (topics.empty() ? "" : ", ") + t->topic + " (" + std::to_string(t->matched()) + ")";
      return topics;
    };
    const std::int64_t give_up = clock.SteadyNowNs() + SecondsToNs(o.wait_for_readers_s);
    while (!Shutdown::Requested() && !short_of().empty() && clock.SteadyNowNs() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (const auto missing = short_of(); !missing.empty())
      spdlog::warn("after {} s, fewer than {} readers matched on: {}; replaying anyway", o.wait_for_readers_s,
                   o.wait_for_readers, missing);
    start_s = std::max(0.0, run.NowS());
  }
  spdlog::info("replaying {} topics from {} at {}x{}", tracks.size(), o.input, speed, o.keep_stamps ? ", stamps as recorded" : "");

  // The recording's time runs from its epoch; replay plays it from the new epoch (this node's
  // start, or the launcher's BEATSYNC_RUN_EPOCH_NS).
  auto cmp = [](const Track* a, const Track* b) { return a->next_ns > b->next_ns; };
  std::priority_queue<Track*, std::vector<Track*>, decltype(cmp)> queue(cmp);
  for (auto& t : tracks) queue.push(t.get());
  // Samples recorded before the recording's epoch (discovery, warm-up) go out at once.
  while (!queue.empty() && !Shutdown::Requested()) {
    Track* t = queue.top();
    queue.pop();
    run.SleepUntil(start_s + NsToSeconds(t->next_ns - old_epoch) / speed);
    t->publish(t->next_cdr, map);
    ++t->published;
    if (t->Advance()) queue.push(t);
  }
  for (const auto& t : tracks) spdlog::info("{:<18} {:>8} samples replayed", t->topic, t->published);
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-replay: a recording back onto DDS"};
  NodeOptions node;
  ReplayOptions o;
  AddNodeOptions(app, node, "replay");
  app.add_option("--input,-i", o.input, "The recording (SQLite)")->required()->check(CLI::ExistingFile);
  app.add_option("--speed", o.speed, "Playback speed (1: as recorded)")->check(CLI::Range(0.01, 1000.0))->capture_default_str();
  app.add_option("--topics", o.topics, "Only these topics (default: all but robot/command)")->delimiter(',');
  app.add_option("--exclude", o.exclude, "Not these topics")->delimiter(',');
  app.add_flag("--keep-stamps", o.keep_stamps, "Publish the stamps as recorded");
  app.add_option("--wait-for-readers", o.wait_for_readers,
                 "Start playing once every topic has this many matched readers (0: at once)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--wait-for-readers-s", o.wait_for_readers_s, "... or after this long, s")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  return RunProgram("beatsync-replay", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    return Run(node, o);
  });
}
