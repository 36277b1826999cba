// beatsync-robot: the robot of the loop: robot::Supervisor (follow, hold, retract, the local
// watchdog, the sysid excitation; robot/supervisor.hpp) over a robot::Backend (the drive;
// backend.hpp). Backend "sim" integrates the continuous plant (config/plant/*.yaml) on real
// time: the command in force is held from the moment it arrives (zero-order hold, the drive's
// transport delay after). robot/state goes out at every control tick, handed to a thread of
// its own (dds::HandoffWriter): the control loop and its watchdog never wait on a DDS write.
#include <cmath>
#include <limits>
#include <mutex>
#include <set>
#include <optional>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/authorised_writers.hpp"
#include "beatsync/common/dds/handoff_writer.hpp"
#include "beatsync/common/dds/health.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/periodic.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/idl/RobotPubSubTypes.h"
#include "beatsync/idl/SafetyPubSubTypes.h"
#include "beatsync/idl/topics.hpp"
#include "beatsync/robot/excitation.hpp"
#include "beatsync/robot/plant.hpp"
#include "beatsync/robot/supervisor.hpp"
#include "beatsync/system/options.hpp"

namespace beatsync {
namespace {

enum class RobotMode { kTrack, kExcitation };

struct RobotConfig {
  std::string plant;                 // plant file (config/plant/NAME.yaml or a path); empty: the system's
  RobotMode mode = RobotMode::kTrack;  // track: follow robot/command; excitation: a sysid experiment
  double rate_hz = 0.0;              // robot/state rate; 0: the system's control rate
  double watchdog_s = 0.05;          // no command for this long while following: retract
  bool follow_safety_mode = true;    // follow commands only while safety/mode is TRACKING
  double retract_distance_m = 0.01;  // retract this far back from where the tool was
  double hold_bandwidth_hz = 2.0;    // the local hold/retract position loop's bandwidth
  double max_command_age_s = 0.1;    // a command computed on a state older than this on arrival is not applied
  double initial_position_m = 0.0;   // sim backend: where the simulated tool starts, m
  std::uint64_t seed = 1;            // sim backend: the encoder noise's random seed
  robot::ExcitationConfig excitation;  // mode excitation
  // The only writers of robot/command it follows (participant names, the nodes' --name).
  std::vector<std::string> command_writers = topics::kRobotCommandWriters;

  static void Describe(config::Schema<RobotConfig>& s) {
    s.Field("plant", &RobotConfig::plant, "plant file (empty: the system's loop.plant)");
    s.Enum("mode", &RobotConfig::mode, "track (follow robot/command) or excitation (sysid experiment)",
           {{"track", RobotMode::kTrack}, {"excitation", RobotMode::kExcitation}});
    s.Field("rate_hz", &RobotConfig::rate_hz, "robot/state rate, Hz (0: the control rate)", config::InRange(0.0, 20000.0));
    s.Field("watchdog_s", &RobotConfig::watchdog_s, "retract after this long without a command, s",
            config::InRange(0.001, 10.0));
    s.Field("follow_safety_mode", &RobotConfig::follow_safety_mode, "follow commands only in safety mode TRACKING");
    s.Field("retract_distance_m", &RobotConfig::retract_distance_m, "retract this far back, m", config::InRange(0.0, 0.1));
    s.Field("hold_bandwidth_hz", &RobotConfig::hold_bandwidth_hz, "local position loop bandwidth, Hz",
            config::InRange(0.1, 50.0));
    s.Field("max_command_age_s", &RobotConfig::max_command_age_s,
            "a robot/command computed on a robot/state older than this when it arrives is not applied, s",
            config::InRange(0.001, 10.0));
    s.Field("initial_position_m", &RobotConfig::initial_position_m, "sim backend: where the simulated tool starts, m",
            config::InRange(-1.0, 1.0));
    s.Field("seed", &RobotConfig::seed, "sim backend: encoder noise seed");
    s.Group("excitation", &RobotConfig::excitation, "system-identification experiment (mode excitation)");
    s.Field("command_writers", &RobotConfig::command_writers,
            "the participants (node names) whose robot/command it follows; any other writer's are dropped");
    s.Check("command_writers", [](const RobotConfig& c) -> std::string {
      return c.command_writers.empty() ? "must name at least one controller" : "";
    });
  }
};

robot::SupervisorConfig SupervisorConfigOf(const RobotConfig& c) {
  robot::SupervisorConfig s;
  s.excitation_mode = c.mode == RobotMode::kExcitation;
  s.watchdog_s = c.watchdog_s;
  s.follow_safety_mode = c.follow_safety_mode;
  s.retract_distance_m = c.retract_distance_m;
  s.hold_bandwidth_hz = c.hold_bandwidth_hz;
  s.max_command_age_s = c.max_command_age_s;
  s.excitation = c.excitation;
  return s;
}

void Log(const robot::Transition& tr) {
  if (tr.to == robot::Phase::kRetracting)
    spdlog::warn("t = {:.3f} s: retracting ({}: {})", tr.t_s, robot::ToString(tr.cause), tr.detail);
  else
    spdlog::info("t = {:.3f} s: {} ({})", tr.t_s, robot::ToString(tr.to), tr.detail);
}

int Run(const NodeOptions& node, const RobotConfig& cfg, const std::optional<system::SystemConfig>& sys) {
  const std::string plant_name = !cfg.plant.empty() ? cfg.plant : (sys ? sys->loop.plant : "");
  if (plant_name.empty()) throw InputError("no plant: give --system or --set plant=NAME");
  const auto plant = robot::LoadPlant(plant_name, node.config_dir);
  const double initial = cfg.initial_position_m;
  const double rate = cfg.rate_hz > 0 ? cfg.rate_hz : (sys ? sys->loop.control_rate_hz : 0.0);
  if (rate <= 0) throw InputError("no rate: give --system or --set rate_hz=...");
  const double dt = 1.0 / rate;

  RealClock clock;
  RunClock run(clock);
  auto participant_options = dds::ParticipantOptionsFor(node);
  participant_options.track_participant_names = true;  // robot/command's writers are checked by name
  auto participant = dds::Participant::Create(participant_options);
  dds::HealthPublisher health(*participant, node.name);
  dds::HandoffWriter<idl::RobotStatePubSubType> writer(*participant, topics::kRobotState, clock, {node.name, "", {}});
  std::mutex mutex;
  robot::SimulatedBackend backend(plant, cfg.seed, initial);
  robot::Supervisor robot(SupervisorConfigOf(cfg), plant, backend);
  std::vector<double> tick_late_us, command_latency_us;

  dds::AuthorisedWriters command_writers(*participant, WriterAuthority(cfg.command_writers));
  std::set<std::string> refusals_logged;
  long refused_commands = 0;
  dds::ReaderOptions<idl::RobotCommandPubSubType> cmd_options;
  cmd_options.on_sample = [&](const idl::RobotCommand& c, const dds::ReceiveInfo& info) {
    const std::int64_t now = clock.SystemNowNs();
    std::lock_guard<std::mutex> lock(mutex);
    if (auto refusal = command_writers.Refusal(info, c.header().source_id())) {
      ++refused_commands;
      if (refusals_logged.insert(*refusal).second) spdlog::error("robot/command refused: {}", *refusal);
      return;
    }
    command_latency_us.push_back(1e-3 * static_cast<double>(now - c.header().stamp_published_ns()));
    const std::uint64_t stale_before = robot.stale_commands();
    robot.OnCommand(run.ToSeconds(now),
                    {c.current_a(), c.header().seq(), now, c.header().stamp_acquired_ns(), c.header().source_id()});
    if (robot.stale_commands() != stale_before && LogNthOccurrence(robot.stale_commands()))
      spdlog::warn("robot/command seq {} from {} not applied: computed on a state {:.0f} ms old (max_command_age_s {:.0f} ms)",
                   c.header().seq(), c.header().source_id(), 1e-6 * static_cast<double>(now - c.header().stamp_acquired_ns()),
                   cfg.max_command_age_s * 1e3);
  };
  dds::ReaderOptions<idl::SafetyModePubSubType> mode_options;
  mode_options.on_sample = [&](const idl::SafetyMode& m, const dds::ReceiveInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    // FEEDBACK_ONLY follows the commands as TRACKING does (the controllers drop the prediction);
    // RETRACT and ESTOP retract.
    robot.OnSafetyMode(run.NowS(), m.mode() == idl::MODE_TRACKING || m.mode() == idl::MODE_FEEDBACK_ONLY, m.reason());
  };
  mode_options.on_event = [&](const dds::StreamEvent& e) {
    // A silent safety monitor is a fault: the robot does not follow without one.
    if (e.kind == dds::StreamEventKind::kDeadlineMissed || e.kind == dds::StreamEventKind::kLivelinessLost) {
      std::lock_guard<std::mutex> lock(mutex);
      robot.OnSafetyModeSilent(run.NowS(), "safety/mode " + std::string(dds::ToString(e.kind)));
    }
  };
  dds::Reader<idl::RobotCommandPubSubType> cmd_reader(*participant, topics::kRobotCommand, cmd_options);
  dds::Reader<idl::SafetyModePubSubType> mode_reader(*participant, topics::kSafetyMode, mode_options);
  spdlog::info("{} backend: plant '{}', {} Hz, start at {:.2f} mm, mode {}", backend.name(), plant.name, rate, initial * 1e3,
               cfg.mode == RobotMode::kTrack ? "track" : "excitation");
  health.Set(dds::NodeStatus::kOk, "idle");

  TickSchedule ticks(dt);
  ticks.Start(run.NowS());
  idl::RobotState state;
  robot::Phase last_phase = robot.phase();
  bool done_reported = false;
  while (!Shutdown::Requested()) {
    const double t = ticks.t_s();
    run.SleepUntil(t);
    if (Shutdown::Requested()) break;
    {
      std::lock_guard<std::mutex> lock(mutex);
      const double now = run.NowS();
      tick_late_us.push_back((now - t) * 1e6);
      const robot::RobotStateOut out = robot.Tick(now);
      state.position_m(out.position_m);
      state.velocity_m_s(out.velocity_m_s);
      state.current_a(out.current_a);
      state.command_current_a(out.command_current_a);
      state.command_seq(out.command_seq);
      state.command_received_ns(out.command_received_ns);
      state.retracting(out.retracting);
      state.command_source(out.command_source);
      state.header().stamp_acquired_ns(run.ToSystemNs(now));
      writer.Post(state);
      for (const auto& tr : robot.TakeTransitions()) Log(tr);
      if (robot.phase() != last_phase) {
        last_phase = robot.phase();
        health.Set(last_phase == robot::Phase::kRetracting ? dds::NodeStatus::kDegraded : dds::NodeStatus::kOk,
                   robot::ToString(last_phase));
      }
      if (!done_reported && robot.excitation_done(now)) {
        done_reported = true;
        spdlog::info("excitation finished after {:.1f} s; holding", cfg.excitation.duration_s);
      }
    }
    ticks.Next(run.NowS());
  }
  std::lock_guard<std::mutex> lock(mutex);
  const Summary late = Summarize(tick_late_us), lat = Summarize(command_latency_us);
  spdlog::info("{} states, {} commands (latency p50 {:.0f} us p99 {:.0f} us), {} retractions; tick lateness p50 {:.0f} us p99 {:.0f} us",
               writer.posted(), robot.commands(), lat.p50, lat.p99, robot.retractions(), late.p50, late.p99);
  if (robot.stale_commands() > 0)
    spdlog::warn("{} robot/command samples not applied: computed on a state older than max_command_age_s", robot.stale_commands());
  if (writer.dropped() > 0)
    spdlog::warn("{} of {} robot/state samples dropped unwritten (the writer's queue of {} was full: a write that waited)",
                 writer.dropped(), writer.posted(), dds::HandoffWriter<idl::RobotStatePubSubType>::kDefaultCapacity);
  if (refused_commands > 0)
    spdlog::error("{} robot/command samples refused from writers other than {}", refused_commands,
                  command_writers.authority().AllowedList());
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-robot: the robot (sim backend: the continuous plant on real time)"};
  NodeOptions node;
  system::SystemOptions system_options;
  AddNodeOptions(app, node, "robot");
  system_options.Add(app, false);
  return RunProgram("beatsync-robot", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    const auto node_config = LoadNodeConfig<RobotConfig>(node);
    if (PrintConfigIfAsked(node, node_config)) return 0;
    return Run(node, node_config, system_options.LoadIfGiven(node.config_dir));
  });
}
