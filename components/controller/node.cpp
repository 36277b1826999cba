// beatsync-controller: one control cycle per robot/state sample. The law (the method file's,
// resolved in the system as the bench resolves it: system::LawFor) tracks the surgeon's offset
// plus the predicted POI motion over its horizon, and writes robot/command. Run twice: the
// primary (--role primary, ownership strength 100) and a hot standby (--role backup, 50); the
// robot applies the strongest live writer's command. Both run the same law on the same inputs,
// and their observers propagate with the input the robot reports it held, so the standby is in
// step when it takes over. The law starts from the first measured position it receives. The
// controller whose command the robot applied (the robot's state says whose; while the robot
// holds or retracts the tool itself, the last one it applied; the primary before any) also
// writes haptic/feedback for the surgeon (control::FeedbackTurn), so the feedback survives a
// takeover and a retraction. In FEEDBACK_ONLY (the safety monitor's
// answer to an irregular rhythm) the prediction is off: the law holds the surgeon's offset from
// the nearest approach of the measured POI (us/poi, in the robot frame) over the last 2 s
// (controller/feedback_only.hpp), so the tool stays off the tissue through the irregular beats.
// After the robot has held or retracted the tool itself, the law closes in on the reference
// from the tool's standoff at a bounded speed (controller/approach.hpp), not at its current limit.
// A cycle spans the control periods since the state last acted on, from the states' stamps
// (controller/state_cadence.hpp): a robot's late tick and the one served with it are one cycle.
#include <algorithm>
#include <cmath>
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
#include "beatsync/controller/approach.hpp"
#include "beatsync/controller/feedback_only.hpp"
#include "beatsync/controller/ownership_return.hpp"
#include "beatsync/controller/prediction.hpp"
#include "beatsync/controller/state_cadence.hpp"
#include "beatsync/controller/tracking_law.hpp"
#include "beatsync/idl/ImagingPubSubTypes.h"
#include "beatsync/idl/MotionPubSubTypes.h"
#include "beatsync/idl/RobotPubSubTypes.h"
#include "beatsync/idl/SafetyPubSubTypes.h"
#include "beatsync/idl/TeleopPubSubTypes.h"
#include "beatsync/idl/topics.hpp"
#include "beatsync/robot/supervisor.hpp"
#include "beatsync/system/method.hpp"
#include "beatsync/system/options.hpp"

namespace beatsync {
namespace {

struct ControllerConfig {
  std::string design_plant;          // plant file the law designs on (empty: the system's plant)
  double feedback_stiffness_n_per_mm = 0.2;  // haptic/feedback: force per mm of tool past the POI
  double max_prediction_age_s = 0.05;        // older predictions: the command goes out, with a warning
  double max_state_age_s = 0.2;              // a robot/state older than this on arrival gets no command
  int max_held_periods = 5;                  // the longest gap between states the observer propagates with the held input
  control::ApproachConfig approach;          // the approach after the robot re-engages the tool
  control::OwnershipReturnConfig ownership_return;  // primary: when it takes robot/command (back) from the standby
  int standby_strength = 10;                 // primary: its ownership strength until then (below the standby's)

  static void Describe(config::Schema<ControllerConfig>& s) {
    s.Field("design_plant", &ControllerConfig::design_plant, "plant file the law designs on (empty: the system's)");
    s.Field("feedback_stiffness_n_per_mm", &ControllerConfig::feedback_stiffness_n_per_mm,
            "haptic force per mm of tool past the POI", config::InRange(0.0, 100.0));
    s.Field("max_prediction_age_s", &ControllerConfig::max_prediction_age_s, "warn above this prediction age, s",
            config::InRange(0.0, 10.0));
    // A backlog of states (this node's reception held up, e.g. in a write that waited 1 s:
    // docs/results.md, "A write that waits") would give commands computed on where the tool
    // was, not where it is; the newest state after the backlog is acted on.
    s.Field("max_state_age_s", &ControllerConfig::max_state_age_s,
            "no command for a robot/state older than this on arrival (acquired by the robot), s",
            config::InRange(0.001, 10.0));
    // The robot's watchdog (robot.yaml) retracts after 50 ms without a command: up to then it
    // holds the last one, and a state after such a gap is one cycle over it (state_cadence.hpp).
    s.Field("max_held_periods", &ControllerConfig::max_held_periods,
            "the longest gap between robot states, in control periods, that the law's observer propagates with the held input",
            config::IntInRange(1, 100));
    s.Group("approach", &ControllerConfig::approach, "the approach after the robot re-engages the tool (controller/approach.hpp)");
    s.Group("ownership_return", &ControllerConfig::ownership_return,
            "primary: when it takes robot/command (back) from the standby");
    s.Field("standby_strength", &ControllerConfig::standby_strength,
            "primary: its ownership strength until it takes the command (below the standby's 50 in config/dds/control.xml)",
            config::IntInRange(0, 49));
  }
};

// The latest motion/predicted: its horizon (control::PredictionHorizon) from t0.
struct Prediction {
  std::int64_t t0_ns = 0;
  control::PredictionHorizon horizon;  // POI, m
  std::uint64_t seq = 0;
  bool valid = false;
  double At(std::int64_t t_ns) const { return horizon.At(NsToSeconds(t_ns - t0_ns)); }
};

int Run(const NodeOptions& node, const ControllerConfig& cfg, const system::SystemConfig& sys,
        const system::MethodConfig& method, const std::string& role) {
  const auto plant = robot::LoadPlant(sys.loop.plant, node.config_dir);
  const auto design = cfg.design_plant.empty() ? plant : robot::LoadPlant(cfg.design_plant, node.config_dir);
  const control::TrackingLawConfig law_config = system::LawFor(method, sys);
  if (law_config.law == control::LawKind::kSmithOne || law_config.law == control::LawKind::kSmithTwo)
    throw InputError("method '" + method.label + "': the Smith predictors need the delayed tool-POI distance, which the live controller does not subscribe to");
  const double dt = 1.0 / sys.loop.control_rate_hz;
  std::optional<control::TrackingLaw> law;  // built on the first robot/state, from its position
  const bool primary = role == "primary";

  RealClock clock;
  RunClock run(clock);
  auto participant = dds::Participant::Create(dds::ParticipantOptionsFor(node));
  dds::HealthPublisher health(*participant, node.name);
  dds::Writer<idl::RobotCommandPubSubType> writer(*participant, topics::kRobotCommand, clock,
                                                  {node.name, primary ? topics::kRobotCommandPrimaryProfile : topics::kRobotCommandBackupProfile, {}});
  // The primary writes below the standby's strength until its commands agree with the applied
  // ones (ownership_return.hpp), then at its profile's strength.
  control::OwnershipReturn ownership(node.name, cfg.ownership_return);
  control::FeedbackTurn feedback_turn(node.name, primary);
  control::Approach approach(cfg.approach);
  control::StateCadence cadence(dt, cfg.max_held_periods);
  const std::uint32_t profile_strength = writer.raw()->get_qos().ownership_strength().value;
  const auto set_strength = [&](std::optional<int> strength) {
    eprosima::fastdds::dds::DataWriterQos q = writer.raw()->get_qos();
    q.ownership_strength().value = strength ? static_cast<std::uint32_t>(*strength) : profile_strength;
    if (writer.raw()->set_qos(q) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw dds::DdsError("robot/command: cannot set the ownership strength to " + std::to_string(q.ownership_strength().value));
    return q.ownership_strength().value;
  };
  if (primary) set_strength(cfg.standby_strength);
  dds::Writer<idl::HapticFeedbackPubSubType> feedback(*participant, topics::kHapticFeedback, clock, dds::WriterOptions{node.name, "", {}});

  std::mutex mutex;
  std::optional<Prediction> prediction;
  std::optional<double> surgeon_offset_m;
  control::FeedbackOnlyReference held_poi;  // us/poi's nearest approach, for FEEDBACK_ONLY
  idl::SafetyModeKind mode = idl::MODE_RETRACT;
  std::uint64_t feedback_only_cycles = 0;
  std::vector<double> compute_us, age_ms;
  std::uint64_t cycles = 0, stale = 0, old_states = 0;

  dds::ReaderOptions<idl::PredictedMotionPubSubType> pred_options;
  pred_options.on_sample = [&](const idl::PredictedMotion& p, const dds::ReceiveInfo&) {
    if (p.poi_m().empty() || !(p.dt_s() > 0)) {
      spdlog::error("motion/predicted seq {} from '{}': {} samples, dt {} s; ignored", p.header().seq(),
                    p.header().source_id(), p.poi_m().size(), p.dt_s());
      return;
    }
    std::lock_guard<std::mutex> lock(mutex);
    prediction = Prediction{p.t0_ns(), {p.dt_s(), p.poi_m()}, p.header().seq(), p.valid()};
  };
  dds::ReaderOptions<idl::SurgeonCommandPubSubType> surgeon_options;
  surgeon_options.on_sample = [&](const idl::SurgeonCommand& s, const dds::ReceiveInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    surgeon_offset_m = s.offset_m();
  };
  dds::ReaderOptions<idl::PoiMeasurementPubSubType> poi_options;
  poi_options.on_sample = [&](const idl::PoiMeasurement& m, const dds::ReceiveInfo&) {
    if (!m.valid() || !std::isfinite(m.poi_position_m())) return;
    std::lock_guard<std::mutex> lock(mutex);
    held_poi.Add(run.ToSeconds(health.clocks().ToLocalNs(m.header().source_id(), m.header().stamp_acquired_ns())),
                 m.poi_position_m());
  };
  dds::ReaderOptions<idl::SafetyModePubSubType> mode_options;
  mode_options.on_sample = [&](const idl::SafetyMode& m, const dds::ReceiveInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    mode = m.mode();
  };
  idl::RobotCommand command;
  command.law(method.label);
  std::uint64_t waited = 0;
  idl::HapticFeedback fb;
  dds::ReaderOptions<idl::RobotStatePubSubType> state_options;
  state_options.on_sample = [&](const idl::RobotState& s, const dds::ReceiveInfo&) {
    const std::int64_t start = clock.SteadyNowNs();
    const double state_age_s = NsToSeconds(clock.SystemNowNs() - s.header().stamp_acquired_ns());
    std::lock_guard<std::mutex> lock(mutex);
    if (state_age_s > cfg.max_state_age_s) {
      if (LogNthOccurrence(++old_states))
        spdlog::warn("robot/state seq {} arrived {:.0f} ms after the robot acquired it (max_state_age_s {:.0f} ms): no command",
                     s.header().seq(), state_age_s * 1e3, cfg.max_state_age_s * 1e3);
      return;
    }
    if (!law) law.emplace(law_config, plant, design, dt, s.position_m());
    if (primary && !ownership.owning() && ownership.OnState(s.command_source(), s.command_current_a())) {
      const auto strength = set_strength(std::nullopt);
      spdlog::info("taking robot/command (strength {}): {}", strength,
                   s.command_source().empty() || s.command_source() == node.name
                       ? std::string("no other controller commands the robot")
                       : fmt::format("{} cycles agreeing with {}'s commands", ownership.agreeing(), s.command_source()));
    }
    if (!prediction || !surgeon_offset_m) {  // nothing to track yet; the robot holds on its own
      if (++waited == 1) spdlog::info("robot/state arrives; waiting for motion/predicted and surgeon/command");
      return;
    }
    const std::int64_t t_ns = s.header().stamp_acquired_ns();
    const double age = NsToSeconds(t_ns - prediction->t0_ns);
    age_ms.push_back(age * 1e3);
    if (age > cfg.max_prediction_age_s && LogNthOccurrence(++stale))
      spdlog::warn("prediction {:.0f} ms old at robot/state seq {}", age * 1e3, s.header().seq());
    control::LawInputs in;
    in.measured_position_m = s.position_m();
    in.surgeon_offset_m = *surgeon_offset_m;
    const std::optional<double> held = held_poi.Held();
    const bool feedback_only = mode == idl::MODE_FEEDBACK_ONLY && held;
    if (feedback_only) ++feedback_only_cycles;
    const auto poi_at = [&](double offset_s) {  // no prediction in FEEDBACK_ONLY: the nearest approach, held
      return feedback_only ? *held : prediction->At(t_ns + SecondsToNs(offset_s));
    };
    const double poi_now = poi_at(0.0);
    const double t_s = NsToSeconds(t_ns);
    const bool robot_holds_tool = s.command_source().empty() || robot::IsRobotsOwnCommandSource(s.command_source());
    approach.OnState(t_s, robot_holds_tool, s.position_m(), *surgeon_offset_m + poi_now);
    in.poi_m = [&](double offset_s) { return poi_at(offset_s) - approach.StandoffAt(t_s + offset_s); };
    in.applied_last_input = s.command_current_a();
    in.periods = cadence.PeriodsAt(t_ns);
    if (in.periods == 0) {  // a late tick's companion: no new cycle, the command in force stays
      if (LogNthOccurrence(cadence.skipped()))
        spdlog::info("robot/state seq {} under half a control period after the last one acted on: no cycle for it ({} so far)",
                     s.header().seq(), cadence.skipped());
      return;
    }
    const double u = law->Update(in);
    const double standoff = approach.StandoffAt(t_s);
    command.header().stamp_acquired_ns(t_ns);
    command.motion_seq(prediction->seq);
    command.state_seq(s.header().seq());
    command.current_a(u);
    command.reference_m(*surgeon_offset_m + poi_now - standoff);
    command.approach_standoff_m(standoff);
    writer.Write(command);
    ownership.OnOwnCommand(u);
    if (feedback_turn.OnState(s.command_source())) {
      // The surgeon feels the tool pressing past the POI (tool - POI > 0), and the safety mode.
      const double past_mm = 1e3 * (s.position_m() - poi_now);
      fb.header().stamp_acquired_ns(t_ns);
      fb.tool_poi_distance_m(s.position_m() - poi_now);
      fb.force_n(-cfg.feedback_stiffness_n_per_mm * std::max(0.0, past_mm));
      fb.mode(mode);
      feedback.Write(fb);
    }
    ++cycles;
    compute_us.push_back(1e-3 * static_cast<double>(clock.SteadyNowNs() - start));
  };
  dds::Reader<idl::PredictedMotionPubSubType> pred_reader(*participant, topics::kMotionPredicted, pred_options);
  dds::Reader<idl::SurgeonCommandPubSubType> surgeon_reader(*participant, topics::kSurgeonCommand, surgeon_options);
  dds::Reader<idl::SafetyModePubSubType> mode_reader(*participant, topics::kSafetyMode, mode_options);
  dds::Reader<idl::PoiMeasurementPubSubType> poi_reader(*participant, topics::kUsPoi, poi_options);
  dds::Reader<idl::RobotStatePubSubType> state_reader(*participant, topics::kRobotState, state_options);
  spdlog::info("{}: system '{}', method '{}': law {}, {} reference steps of {:.2f} ms, plant '{}', design '{}'", role,
               sys.name, method.label, control::ToString(law_config.law), control::ReferenceSteps(law_config), dt * 1e3,
               plant.name, design.name);
  health.Set(dds::NodeStatus::kOk, role);
  while (!Shutdown::Requested()) Shutdown::WaitFor(std::chrono::milliseconds(100));
  std::lock_guard<std::mutex> lock(mutex);
  const Summary c = Summarize(compute_us), a = Summarize(age_ms);
  spdlog::info("{} cycles ({} in FEEDBACK_ONLY); compute p50 {:.0f} us p99 {:.0f} us; prediction age p50 {:.2f} ms p99 {:.2f} ms", cycles, feedback_only_cycles,
               c.p50, c.p99, a.p50, a.p99);
  if (cadence.skipped() > 0)
    spdlog::info("{} robot/state samples under half a control period after the one before: no cycle for them", cadence.skipped());
  if (old_states > 0) spdlog::warn("{} robot/state samples arrived older than max_state_age_s: no command for them", old_states);
  return 0;
}

}  // namespace
}  // namespace beatsync

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-controller: robot/state + motion/predicted + surgeon/command -> robot/command"};
  NodeOptions node;
  system::SystemOptions system_options;
  system::MethodOptions method_options;
  std::string role = "primary";
  AddNodeOptions(app, node, "controller");
  system_options.Add(app, true);
  method_options.Add(app);
  app.add_option("--role", role, "primary (ownership strength 100) or backup (50)")
      ->check(CLI::IsMember({"primary", "backup"}))
      ->capture_default_str();
  return RunProgram("beatsync-controller", app, [&] {
    app.parse(argc, argv);
    StartNode(node);
    const auto node_config = LoadNodeConfig<ControllerConfig>(node);
    if (PrintConfigIfAsked(node, node_config)) return 0;
    const system::SystemConfig sys = *system_options.LoadIfGiven(node.config_dir);
    const system::MethodConfig method = system::LoadMethod(method_options.NameIn(sys), node.config_dir, method_options.sets);
    return Run(node, node_config, sys, method, role);
  });
}
