// beatsync-safety-monitor: publishes safety/mode, the mode every node obeys
// (safety_monitor/mode_arbiter.hpp): ESTOP on a tool-tissue violation, RETRACT on a stream fault
// that cannot be ridden through or a limit fault (limits.hpp, checked on every sample it
// receives), FEEDBACK_ONLY while the cardiac state machine (paper 002 Fig. 8) is in F, TRACKING
// otherwise. Also heart/state: the cardiac state and the heart rate from the detected ECG waves.
// Both on change and at 10 Hz.
#include <cmath>
#include <memory>
#include <optional>
#include <mutex>
#include <set>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/health.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/idl/convert.hpp"
#include "beatsync/idl/topics.hpp"
#include "beatsync/common/dds/authorised_writers.hpp"
#include "beatsync/safety_monitor/mode_arbiter.hpp"
#include "sample_limits.hpp"

namespace beatsync {
namespace {

struct SafetyMonitorConfig {
  // The streams the loop cannot run without.
  std::vector<std::string> watch = {topics::kUsPoi.name,     topics::kEcgWave.name,      topics::kMotionPredicted.name,
                                    topics::kRobotState.name, topics::kRobotCommand.name, topics::kSurgeonCommand.name};
  // Of those, the ones whose samples must also say they are valid (a prediction made without
  // measurements is not one to track; a frame without a POI now and then is normal).
  std::vector<std::string> require_valid = {topics::kMotionPredicted.name};
  bool latch = false;             // a fault keeps RETRACT until the monitor restarts
  double recovery_s = 1.0;        // unlatched: every stream clean this long before tracking resumes
  // A missed deadline retracts only once the stream has been silent this long: a host freeze of
  // 10-15 ms makes a 20 ms stream late by a few ms, a gap the controllers cover from the
  // prediction horizon (200 ms with LQ-MPC) and the surgeon's last offset. Below the robot's
  // own 50 ms watchdog, which still retracts on a silent command stream by itself.
  double ride_through_s = 0.04;
  // Longer lines where the loop holds what covers the gap (scripts/gap_sweep.py measured both
  // sides: motion/predicted gaps up to 200 ms ridden through cost nothing against the 220 ms
  // horizon); robot/state and robot/command keep 40 ms, below the robot's own 50 ms watchdog.
  struct TopicRideThrough {
    std::string topic;
    double gap_s = 0.04;
    static void Describe(config::Schema<TopicRideThrough>& s) {
      s.Field("topic", &TopicRideThrough::topic, "a watched topic", config::NotEmpty());
      s.Field("gap_s", &TopicRideThrough::gap_s, "its gaps up to this long are ridden through, s",
              config::InRange(0.0, 1.0));
    }
  };
  std::vector<TopicRideThrough> ride_through_topics = {
      {topics::kMotionPredicted.name, 0.15}, {topics::kSurgeonCommand.name, 0.15}, {topics::kUsPoi.name, 0.10}};
  int resume_beats = 2;  // after a retraction, QRS seen with every input healthy before following again
  double publish_rate_hz = 10.0;  // safety/mode and heart/state, besides every change
  safety::CardiacStateConfig cardiac;  // the cardiac state machine on the ECG waves
  safety::LimitsConfig limits;         // the limits checked on every sample
  safety::ForecastWatchConfig forecast;  // the measured POI against the forecast the loop follows
  // The only writers of robot/command it accepts (participant names, the nodes' --name): a
  // command from any other is a security event that retracts.
  std::vector<std::string> command_writers = topics::kRobotCommandWriters;

  static void Describe(config::Schema<SafetyMonitorConfig>& s) {
    s.Field("watch", &SafetyMonitorConfig::watch, "topics that must be alive and in deadline to track");
    s.Check("watch", [](const SafetyMonitorConfig& c) -> std::string {
      std::vector<std::string> all;
      topics::ForEachTopic([&](const auto& topic) { all.emplace_back(topic.name); });
      for (const auto& t : c.watch)
        if (std::find(all.begin(), all.end(), t) == all.end()) return "'" + t + "' is not a topic of the system";
      return c.watch.empty() ? "must name at least one topic" : "";
    });
    s.Field("require_valid", &SafetyMonitorConfig::require_valid,
            "watched topics whose samples must also be valid (motion/predicted: a prediction without measurements)");
    s.Check("require_valid", [](const SafetyMonitorConfig& c) -> std::string {
      for (const auto& t : c.require_valid) {
        if (std::find(c.watch.begin(), c.watch.end(), t) == c.watch.end()) return "'" + t + "' is not in watch";
        if (t != topics::kMotionPredicted.name && t != topics::kUsPoi.name)
          return "'" + t + "' has no valid flag (" + topics::kMotionPredicted.name + ", " + topics::kUsPoi.name + " do)";
      }
      return "";
    });
    s.Field("latch", &SafetyMonitorConfig::latch, "a fault keeps RETRACT until restart");
    s.Field("recovery_s", &SafetyMonitorConfig::recovery_s,
            "unlatched: every stream clean this long before tracking resumes, s", config::InRange(0.0, 600.0));
    s.Field("ride_through_s", &SafetyMonitorConfig::ride_through_s,
            "a missed deadline retracts once the stream is this long silent (0: at once), s", config::InRange(0.0, 1.0));
    s.List("ride_through_topics", &SafetyMonitorConfig::ride_through_topics,
           "per topic, the gap ridden through instead of ride_through_s");
    s.Check("ride_through_topics", [](const SafetyMonitorConfig& c) -> std::string {
      // A line for a topic not watched is unused (watch may be narrowed without it); one for
      // a topic the system does not have is a mistake.
      std::vector<std::string> all;
      topics::ForEachTopic([&](const auto& topic) { all.emplace_back(topic.name); });
      for (const auto& r : c.ride_through_topics)
        if (std::find(all.begin(), all.end(), r.topic) == all.end()) return "'" + r.topic + "' is not a topic of the system";
      return "";
    });
    s.Field("resume_beats", &SafetyMonitorConfig::resume_beats,
            "after a retraction, QRS seen with every input healthy again before following (0: none)",
            config::IntInRange(0, 100));
    s.Field("publish_rate_hz", &SafetyMonitorConfig::publish_rate_hz, "periodic publication rate, Hz",
            config::InRange(4.0, 1000.0));
    s.Group("cardiac", &SafetyMonitorConfig::cardiac, "the cardiac state machine (paper 002 Fig. 8) on the ECG waves");
    s.Group("limits", &SafetyMonitorConfig::limits, "the limits checked on every sample received");
    s.Group("forecast", &SafetyMonitorConfig::forecast,
            "the measured POI against the forecast the loop followed when it was acquired");
    s.Field("command_writers", &SafetyMonitorConfig::command_writers,
            "the participants (node names) whose robot/command it accepts; any other writer retracts");
    s.Check("command_writers", [](const SafetyMonitorConfig& c) -> std::string {
      return c.command_writers.empty() ? "must name at least one controller" : "";
    });
  }
};

idl::SafetyModeKind ToIdl(safety::Mode m) {
  switch (m) {
    case safety::Mode::kTracking: return idl::MODE_TRACKING;
    case safety::Mode::kFeedbackOnly: return idl::MODE_FEEDBACK_ONLY;
    case safety::Mode::kRetract: return idl::MODE_RETRACT;
    case safety::Mode::kEstop: return idl::MODE_ESTOP;
  }
  return idl::MODE_ESTOP;
}

int Run(const NodeOptions& node, const SafetyMonitorConfig& cfg) {
  RealClock clock;
  RunClock run(clock);
  auto participant_options = dds::ParticipantOptionsFor(node);
  participant_options.track_participant_names = true;  // robot/command's writers are checked by name
  auto participant = dds::Participant::Create(participant_options);
  dds::HealthPublisher health(*participant, node.name);
  dds::Writer<idl::SafetyModePubSubType> mode_writer(*participant, topics::kSafetyMode, clock, {node.name, "", {}});
  dds::Writer<idl::HeartStatePubSubType> heart_writer(*participant, topics::kHeartState, clock, {node.name, "", {}});
  dds::Writer<idl::SecurityEventPubSubType> security_writer(*participant, topics::kSecurityEvent, clock, {node.name, "", {}});
  std::mutex mutex;
  safety::ModeArbiter arbiter(cfg.watch, {.latch = cfg.latch, .recovery_s = cfg.recovery_s, .ride_through_s = cfg.ride_through_s},
                              cfg.cardiac, cfg.limits, cfg.resume_beats, cfg.forecast);
  for (const auto& r : cfg.ride_through_topics) arbiter.streams().SetRideThrough(r.topic, r.gap_s);
  safety::StreamWatch& watch = arbiter.streams();
  safety::CardiacStateMachine& cardiac = arbiter.cardiac();
  safety::Limits& limits = arbiter.limits();
  safety::Decision published{safety::Mode::kEstop, "", ""};
  safety::CardiacPhase phase = safety::CardiacPhase::kUnknown;
  double phase_entered = 0;

  auto publish_mode = [&](bool force) {
    const safety::Decision& d = arbiter.Decide(run.NowS());
    if (!force && d.mode == published.mode && d.reason == published.reason) return;
    if (d.mode != published.mode || d.reason != published.reason)
      spdlog::log(d.mode == safety::Mode::kTracking ? spdlog::level::info : spdlog::level::warn, "{}: {}",
                  safety::ToString(d.mode), d.reason);
    published = d;
    idl::SafetyMode m;
    m.header().stamp_acquired_ns(clock.SystemNowNs());
    m.mode(ToIdl(d.mode));
    m.reason(d.reason);
    m.trigger(d.trigger);
    mode_writer.Write(m);
    health.Set(d.mode == safety::Mode::kTracking ? dds::NodeStatus::kOk : dds::NodeStatus::kDegraded, d.reason);
  };
  auto publish_heart = [&](double t, bool force) {
    const safety::CardiacPhase p = cardiac.PhaseAt(t);
    if (!force && p == phase) return;
    if (p != phase) {
      phase = p;
      phase_entered = t;
    }
    idl::HeartState h;
    h.header().stamp_acquired_ns(run.ToSystemNs(t));
    h.state(idl::ToIdl(p));
    h.state_entered_ns(run.ToSystemNs(phase_entered));
    h.rr_s(cardiac.rr_s());
    h.heart_rate_bpm(cardiac.heart_rate_bpm());
    h.reason(cardiac.irregular() ? cardiac.reason() : std::string(ToString(p)));
    heart_writer.Write(h);
  };

  // Each distinct refusal once on security/event (a stranger writes at the control rate).
  std::set<std::string> security_reported;
  auto publish_security = [&](const std::string& kind, const std::string& topic, const std::string& detail) {
    if (!security_reported.insert(kind + topic + detail).second) return;
    spdlog::error("security event: {}{}{}", kind, topic.empty() ? "" : " on " + topic, ": " + detail);
    idl::SecurityEvent e;
    e.header().stamp_acquired_ns(clock.SystemNowNs());
    e.kind(kind);
    e.topic(topic);
    e.detail(detail);
    security_writer.Write(e);
  };
  participant->OnSecurityEvent([&](const dds::SecurityEvent& e) {
    std::lock_guard<std::mutex> lock(mutex);
    publish_security("authentication_refused", "", e.what);
  });
  dds::AuthorisedWriters command_writers(*participant, WriterAuthority(cfg.command_writers));

  SampleLimits sample_limits(limits, arbiter.forecast(), run);
  std::vector<std::shared_ptr<void>> readers;
  const std::set<std::string> watched(cfg.watch.begin(), cfg.watch.end());
  topics::ForEachTopic([&](const auto& entry) {
    using PubSub = typename std::decay_t<decltype(entry)>::PubSub;
    using Sample = typename PubSub::type;
    const std::string topic = entry.name;
    const bool is_wave = topic == topics::kEcgWave.name;
    // robot/command is read even unwatched: its writers are checked (command_writers).
    const bool is_command = topic == topics::kRobotCommand.name;
    if (!watched.count(topic) && !is_wave && !is_command) return;
    const bool watch_it = watched.count(topic) > 0;
    const bool check_valid = std::count(cfg.require_valid.begin(), cfg.require_valid.end(), topic) > 0;
    dds::ReaderOptions<PubSub> options;
    options.on_sample = [&, topic, watch_it, check_valid](const Sample& s, const dds::ReceiveInfo& info) {
      std::lock_guard<std::mutex> lock(mutex);
      const double now = run.NowS();
      if constexpr (std::is_same_v<Sample, idl::RobotCommand>) {
        // Not a command of the loop: it says nothing of the loop's health, and it retracts.
        if (auto refusal = command_writers.Refusal(info, s.header().source_id())) {
          publish_security("unauthorised_writer", topic, *refusal);
          arbiter.OnViolation({safety::LimitFault::kUnauthorisedWriter, topic, "security: " + *refusal, now});
          publish_mode(false);
          return;
        }
      }
      // Another cart's stamps on this node's clock.
      const std::int64_t source_offset_ns = health.clocks().SourceOffsetNs(s.header().source_id());
      if (auto v = sample_limits.Check(s, topic, now, source_offset_ns)) arbiter.OnViolation(*v);
      if constexpr (std::is_same_v<Sample, idl::EcgWave>) {
        cardiac.Tick(now);
        cardiac.OnWave(idl::FromIdl(s, run, source_offset_ns));
        publish_heart(now, false);
      }
      if (watch_it) {
        bool valid = true;
        if constexpr (requires { s.valid(); }) valid = !check_valid || s.valid();
        watch.OnSample(topic, now, valid);
      }
      publish_mode(false);
    };
    if (watch_it) {
      options.on_event = [&, topic](const dds::StreamEvent& e) {
        safety::StreamFault f = safety::StreamFault::kNone;
        if (e.kind == dds::StreamEventKind::kDeadlineMissed) f = safety::StreamFault::kDeadlineMissed;
        if (e.kind == dds::StreamEventKind::kLivelinessLost && e.alive_count == 0) f = safety::StreamFault::kLivelinessLost;
        if (e.kind == dds::StreamEventKind::kUnmatched && e.matched_count == 0) f = safety::StreamFault::kUnmatched;
        if (f == safety::StreamFault::kNone) return;
        std::lock_guard<std::mutex> lock(mutex);
        watch.OnFault(topic, f, run.NowS());
        publish_mode(false);
      };
    }
    readers.push_back(std::make_shared<dds::Reader<PubSub>>(*participant, topic, options));
  });
  spdlog::info("watching {} streams ({})", cfg.watch.size(),
               cfg.latch ? std::string("latched") : fmt::format("resume after {} s clean", cfg.recovery_s));
  {
    std::lock_guard<std::mutex> lock(mutex);
    publish_mode(true);
  }
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / cfg.publish_rate_hz));
  while (!Shutdown::Requested()) {
    Shutdown::WaitFor(period);
    std::lock_guard<std::mutex> lock(mutex);
    cardiac.Tick(run.NowS());
    publish_mode(true);
    publish_heart(run.NowS(), true);
  }
  readers.clear();
  spdlog::info("{} stream gaps ridden through (shorter than {:.0f} ms); {} limit violations; {} entries into F; "
               "the motion broke from its forecast {} times",
               watch.ridden_through(), cfg.ride_through_s * 1e3, arbiter.violations(), cardiac.entries_into_f(),
               arbiter.forecast().breaks());
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-safety-monitor: streams, limits and the cardiac state -> safety/mode; ECG waves -> heart/state"};
  NodeOptions node;
  AddNodeOptions(app, node, "safety-monitor");
  return RunProgram("beatsync-safety-monitor", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    const auto node_config = LoadNodeConfig<SafetyMonitorConfig>(node);
    if (PrintConfigIfAsked(node, node_config)) return 0;
    return Run(node, node_config);
  });
}
