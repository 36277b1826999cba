// beatsync-robot: the robot of the loop. Backend "sim" integrates the continuous plant
// (config/plant/*.yaml) on real time: the command in force is held from the moment it arrives
// (zero-order hold, the drive's transport delay after), and robot/state goes out at every
// control tick. It follows robot/command only while safety/mode says TRACKING; otherwise, and
// when commands stop arriving (the local watchdog), it retracts the tool on a local position
// loop. Mode "excitation" runs a system-identification experiment instead (chirp, multisine
// or PRBS current on a weak position loop) for beatsync-sysid to fit from the recording.
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/health.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/run_clock.hpp"
#include "beatsync/common/stats.hpp"
#include "beatsync/idl/RobotPubSubTypes.h"
#include "beatsync/idl/SafetyPubSubTypes.h"
#include "beatsync/robot/excitation.hpp"
#include "beatsync/robot/plant.hpp"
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
  double initial_position_m = 0.0;   // sim backend: where the simulated tool starts, m
  std::uint64_t seed = 1;            // sim backend: the encoder noise's random seed
  robot::ExcitationConfig excitation;  // mode excitation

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
    s.Field("initial_position_m", &RobotConfig::initial_position_m, "sim backend: where the simulated tool starts, m",
            config::InRange(-1.0, 1.0));
    s.Field("seed", &RobotConfig::seed, "sim backend: encoder noise seed");
    s.Group("excitation", &RobotConfig::excitation, "system-identification experiment (mode excitation)");
  }
};

enum class Phase { kIdle, kFollowing, kRetracting, kExcitation };
const char* ToString(Phase p) {
  switch (p) {
    case Phase::kIdle: return "idle";
    case Phase::kFollowing: return "following";
    case Phase::kRetracting: return "retracting";
    case Phase::kExcitation: return "excitation";
  }
  return "?";
}

class SimRobot {
 public:
  SimRobot(const RobotConfig& cfg, const robot::PlantConfig& plant, double initial_m, std::uint64_t seed)
      : cfg_(cfg), plant_(plant), robot_(plant, seed, initial_m), hold_target_m_(initial_m),
        sign_(robot::VelocityGain(plant) < 0 ? -1.0 : 1.0), excitation_(cfg.excitation) {
    // The local loop: a PD on the position whose gains put its poles near the bandwidth.
    const double w = 2 * M_PI * cfg.hold_bandwidth_hz;
    const double gain = std::fabs(robot::VelocityGain(plant));  // (m/s) per unit input
    kp_ = w / std::max(gain, 1e-12);
    if (cfg.mode == RobotMode::kExcitation) phase_ = Phase::kExcitation;
  }

  // Integrates the plant up to t with the input in force.
  void AdvanceTo(double t) {
    if (!started_) {
      t_ = t;
      started_ = true;
      return;
    }
    if (t > t_) robot_.Step(u_, t - t_);
    t_ = std::max(t_, t);
  }

  void OnCommand(double t, const idl::RobotCommand& c, std::int64_t received_ns) {
    AdvanceTo(t);
    last_command_t_ = t;
    ++commands_;
    if (phase_ == Phase::kIdle && tracking_allowed()) Enter(Phase::kFollowing, t, "commands and safety mode TRACKING");
    if (phase_ != Phase::kFollowing) return;
    u_ = std::clamp(c.current_a(), -plant_.input_limit, plant_.input_limit);
    command_seq_ = c.header().seq();
    command_received_ns_ = received_ns;
    command_source_ = c.header().source_id();
  }

  void OnSafetyMode(double t, idl::SafetyModeKind mode, const std::string& reason) {
    AdvanceTo(t);
    const bool was_tracking = safety_tracking_;
    safety_tracking_ = mode == idl::MODE_TRACKING;
    if (phase_ == Phase::kFollowing && cfg_.follow_safety_mode && !safety_tracking_)
      Enter(Phase::kRetracting, t, "safety mode: " + reason);
    // After a retraction (the monitor's or the watchdog's), a new TRACKING re-arms the robot:
    // the monitor has seen every stream clean again since it last said otherwise.
    if (phase_ == Phase::kRetracting && safety_tracking_ && (retract_reason_is_safety_ || !was_tracking))
      Enter(Phase::kIdle, t, "safety mode TRACKING again");
  }

  // One control tick at t: watchdog, local loop, and the state to publish.
  void Tick(double t, idl::RobotState* s) {
    AdvanceTo(t);
    const double y = robot_.MeasuredPosition();
    if (phase_ == Phase::kFollowing && t - last_command_t_ > cfg_.watchdog_s)
      Enter(Phase::kRetracting, t, "watchdog: no robot/command for " + std::to_string(static_cast<int>((t - last_command_t_) * 1e3)) + " ms");
    switch (phase_) {
      case Phase::kIdle:
      case Phase::kRetracting:
        u_ = std::clamp(sign_ * kp_ * (hold_target_m_ - y), -plant_.input_limit, plant_.input_limit);
        command_source_ = "robot";
        break;
      case Phase::kExcitation: {
        if (excitation_start_ < 0) excitation_start_ = t;
        u_ = std::clamp(excitation_.CommandAt(t - excitation_start_, y, sign_), -plant_.input_limit,
                        plant_.input_limit);
        command_source_ = "excitation";
        break;
      }
      case Phase::kFollowing:
        break;
    }
    s->position_m(y);
    s->velocity_m_s(robot_.velocity_m_s());
    // The mean current over the tick period that just ended (sysid pairs it with the positions
    // at that period's ends): exact, however late this tick came.
    const double integral = robot_.applied_integral();
    // (The first state has no period behind it: the input applied now.)
    s->current_a(last_tick_t_ && t_ > *last_tick_t_ ? (integral - last_tick_integral_) / (t_ - *last_tick_t_)
                                                    : robot_.applied_input());
    last_tick_t_ = t_;
    last_tick_integral_ = integral;
    s->command_current_a(u_);
    s->command_seq(command_seq_);
    s->command_received_ns(command_received_ns_);
    s->retracting(phase_ == Phase::kRetracting);
    s->command_source(command_source_);
  }

  bool tracking_allowed() const { return !cfg_.follow_safety_mode || safety_tracking_; }
  Phase phase() const { return phase_; }
  std::uint64_t commands() const { return commands_; }
  int retractions() const { return retractions_; }
  bool excitation_done(double t) const {
    return phase_ == Phase::kExcitation && excitation_start_ >= 0 && t - excitation_start_ > cfg_.excitation.duration_s;
  }

 private:
  void Enter(Phase p, double t, const std::string& why) {
    if (p == Phase::kRetracting) {
      hold_target_m_ = robot_.position_m() - cfg_.retract_distance_m;
      ++retractions_;
      retract_reason_is_safety_ = why.rfind("safety", 0) == 0;
      spdlog::warn("t = {:.3f} s: retracting ({})", t, why);
    } else {
      if (p == Phase::kIdle) hold_target_m_ = robot_.position_m();
      spdlog::info("t = {:.3f} s: {} ({})", t, ToString(p), why);
    }
    phase_ = p;
  }

  RobotConfig cfg_;
  robot::PlantConfig plant_;
  robot::SimulatedRobot robot_;
  double hold_target_m_;
  double sign_;
  double kp_ = 0;
  robot::Excitation excitation_;
  double excitation_start_ = -1;
  Phase phase_ = Phase::kIdle;
  bool started_ = false;
  double t_ = 0, u_ = 0;
  std::optional<double> last_tick_t_;  // the previous tick, for the mean current over a period
  double last_tick_integral_ = 0;
  double last_command_t_ = -1e300;
  bool safety_tracking_ = false;
  bool retract_reason_is_safety_ = false;
  std::uint64_t command_seq_ = 0, commands_ = 0;
  std::int64_t command_received_ns_ = 0;
  std::string command_source_ = "robot";
  int retractions_ = 0;
};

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
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  dds::HealthPublisher health(*participant, node.name);
  dds::Writer<idl::RobotStatePubSubType> writer(*participant, "robot/state", clock, {node.name, "", {}});
  std::mutex mutex;
  SimRobot robot(cfg, plant, initial, cfg.seed);
  std::vector<double> tick_late_us, command_latency_us;

  dds::ReaderOptions<idl::RobotCommandPubSubType> cmd_options;
  cmd_options.on_sample = [&](const idl::RobotCommand& c, const dds::ReceiveInfo&) {
    const std::int64_t now = clock.SystemNowNs();
    std::lock_guard<std::mutex> lock(mutex);
    command_latency_us.push_back(1e-3 * static_cast<double>(now - c.header().stamp_published_ns()));
    robot.OnCommand(run.ToSeconds(now), c, now);
  };
  dds::ReaderOptions<idl::SafetyModePubSubType> mode_options;
  mode_options.on_sample = [&](const idl::SafetyMode& m, const dds::ReceiveInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    robot.OnSafetyMode(run.NowS(), m.mode(), m.reason());
  };
  mode_options.on_event = [&](const dds::StreamEvent& e) {
    // A silent safety monitor is a fault: the robot does not follow without one.
    if (e.kind == dds::StreamEventKind::kDeadlineMissed || e.kind == dds::StreamEventKind::kLivelinessLost) {
      std::lock_guard<std::mutex> lock(mutex);
      robot.OnSafetyMode(run.NowS(), idl::MODE_RETRACT, "safety/mode " + std::string(dds::ToString(e.kind)));
    }
  };
  dds::Reader<idl::RobotCommandPubSubType> cmd_reader(*participant, "robot/command", cmd_options);
  dds::Reader<idl::SafetyModePubSubType> mode_reader(*participant, "safety/mode", mode_options);
  spdlog::info("sim backend: plant '{}', {} Hz, start at {:.2f} mm, mode {}", plant.name, rate, initial * 1e3,
               cfg.mode == RobotMode::kTrack ? "track" : "excitation");
  health.Set(dds::NodeStatus::kOk, "idle");

  long k = std::max(0L, static_cast<long>(std::ceil(run.NowS() / dt)));
  idl::RobotState state;
  Phase last_phase = robot.phase();
  bool done_reported = false;
  while (!Shutdown::Requested()) {
    const double t = static_cast<double>(k) * dt;
    run.SleepUntil(t);
    if (Shutdown::Requested()) break;
    {
      std::lock_guard<std::mutex> lock(mutex);
      const double now = run.NowS();
      tick_late_us.push_back((now - t) * 1e6);
      robot.Tick(now, &state);
      state.header().stamp_acquired_ns(run.ToSystemNs(now));
      writer.Write(state);
      if (robot.phase() != last_phase) {
        last_phase = robot.phase();
        health.Set(last_phase == Phase::kRetracting ? dds::NodeStatus::kDegraded : dds::NodeStatus::kOk, ToString(last_phase));
      }
      if (!done_reported && robot.excitation_done(now)) {
        done_reported = true;
        spdlog::info("excitation finished after {:.1f} s; holding", cfg.excitation.duration_s);
      }
    }
    k = std::max(k + 1, static_cast<long>(std::floor(run.NowS() / dt)));
  }
  std::lock_guard<std::mutex> lock(mutex);
  const Summary late = Summarize(tick_late_us), lat = Summarize(command_latency_us);
  spdlog::info("{} states, {} commands (latency p50 {:.0f} us p99 {:.0f} us), {} retractions; tick lateness p50 {:.0f} us p99 {:.0f} us",
               writer.next_seq(), robot.commands(), lat.p50, lat.p99, robot.retractions(), late.p50, late.p99);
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
