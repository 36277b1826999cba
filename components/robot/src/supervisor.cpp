#include "beatsync/robot/supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace beatsync::robot {

const char* ToString(Phase p) {
  switch (p) {
    case Phase::kIdle: return "idle";
    case Phase::kFollowing: return "following";
    case Phase::kRetracting: return "retracting";
    case Phase::kExcitation: return "excitation";
  }
  return "?";
}

const char* ToString(RetractCause c) {
  switch (c) {
    case RetractCause::kNone: return "none";
    case RetractCause::kSafetyMode: return "safety mode";
    case RetractCause::kSafetyModeSilent: return "safety/mode silent";
    case RetractCause::kWatchdog: return "watchdog";
  }
  return "?";
}

bool IsRobotsOwnCommandSource(const std::string& source) {
  return source == kOwnCommandSource || source == kExcitationCommandSource;
}

Supervisor::Supervisor(const SupervisorConfig& config, const PlantConfig& plant, Backend& backend)
    : config_(config),
      input_limit_(plant.input_limit),
      backend_(backend),
      sign_(VelocityGain(plant) < 0 ? -1.0 : 1.0),
      // The local loop: a proportional position loop on the integrating plant, its pole at
      // the bandwidth: (m/s) per unit input times kp = 2 pi f.
      kp_(2 * M_PI * config.hold_bandwidth_hz / std::max(std::fabs(VelocityGain(plant)), 1e-12)),
      excitation_(config.excitation),
      hold_target_m_(backend.MeasuredPositionM()) {
  if (config.excitation_mode) phase_ = Phase::kExcitation;
}

void Supervisor::OnCommand(double t, const RobotCommandIn& c) {
  backend_.AdvanceTo(t);
  if (c.state_acquired_ns != 0 && c.received_ns - c.state_acquired_ns > static_cast<std::int64_t>(config_.max_command_age_s * 1e9)) {
    ++stale_commands_;
    return;
  }
  last_command_t_ = t;
  ++commands_;
  if (phase_ == Phase::kIdle && tracking_allowed()) Enter(Phase::kFollowing, t, RetractCause::kNone, "commands and safety mode TRACKING");
  if (phase_ != Phase::kFollowing) return;
  u_ = std::clamp(c.current_a, -input_limit_, input_limit_);
  backend_.Apply(u_);
  command_seq_ = c.seq;
  command_received_ns_ = c.received_ns;
  command_source_ = c.source;
}

void Supervisor::SafetyNotTracking(double t, RetractCause cause, const std::string& reason) {
  safety_tracking_ = false;
  if (phase_ == Phase::kFollowing && config_.follow_safety_mode) Enter(Phase::kRetracting, t, cause, reason);
}

void Supervisor::OnSafetyMode(double t, bool tracking, const std::string& reason) {
  backend_.AdvanceTo(t);
  const bool was_tracking = safety_tracking_;
  if (!tracking) {
    SafetyNotTracking(t, RetractCause::kSafetyMode, reason);
    return;
  }
  safety_tracking_ = true;
  // After a retraction, a new TRACKING re-arms the robot when the monitor has seen the fault:
  // it retracted us itself (or fell silent), or it said otherwise since. After a watchdog
  // retraction the monitor may not have seen the gap, so an unbroken TRACKING does not re-arm.
  const bool monitor_saw_it = cause_ == RetractCause::kSafetyMode || cause_ == RetractCause::kSafetyModeSilent;
  if (phase_ == Phase::kRetracting && (monitor_saw_it || !was_tracking))
    Enter(Phase::kIdle, t, RetractCause::kNone, "safety mode TRACKING again");
}

void Supervisor::OnSafetyModeSilent(double t, const std::string& what) {
  backend_.AdvanceTo(t);
  SafetyNotTracking(t, RetractCause::kSafetyModeSilent, what);
}

RobotStateOut Supervisor::Tick(double t) {
  backend_.AdvanceTo(t);
  const double y = backend_.MeasuredPositionM();
  if (phase_ == Phase::kFollowing && t - last_command_t_ > config_.watchdog_s)
    Enter(Phase::kRetracting, t, RetractCause::kWatchdog,
          "no robot/command for " + std::to_string(static_cast<int>((t - last_command_t_) * 1e3)) + " ms");
  switch (phase_) {
    case Phase::kIdle:
    case Phase::kRetracting:
      u_ = std::clamp(sign_ * kp_ * (hold_target_m_ - y), -input_limit_, input_limit_);
      command_source_ = kOwnCommandSource;
      backend_.Apply(u_);
      break;
    case Phase::kExcitation:
      if (excitation_start_ < 0) excitation_start_ = t;
      u_ = std::clamp(excitation_.CommandAt(t - excitation_start_, y, sign_), -input_limit_, input_limit_);
      command_source_ = kExcitationCommandSource;
      backend_.Apply(u_);
      break;
    case Phase::kFollowing:
      break;
  }
  RobotStateOut s;
  s.position_m = y;
  s.velocity_m_s = backend_.VelocityMS();
  // The mean current over the tick period that just ended (sysid pairs it with the positions at
  // that period's ends): exact, however late this tick came. The first state has no period
  // behind it: the input applied now.
  const double now = backend_.TimeS();
  const double integral = backend_.AppliedIntegral();
  s.current_a = last_tick_t_ && now > *last_tick_t_ ? (integral - last_tick_integral_) / (now - *last_tick_t_)
                                                    : backend_.AppliedInput();
  last_tick_t_ = now;
  last_tick_integral_ = integral;
  s.command_current_a = u_;
  s.command_seq = command_seq_;
  s.command_received_ns = command_received_ns_;
  s.retracting = phase_ == Phase::kRetracting;
  s.command_source = command_source_;
  return s;
}

bool Supervisor::excitation_done(double t) const {
  return phase_ == Phase::kExcitation && excitation_start_ >= 0 && t - excitation_start_ > config_.excitation.duration_s;
}

std::vector<Transition> Supervisor::TakeTransitions() {
  std::vector<Transition> out;
  out.swap(transitions_);
  return out;
}

void Supervisor::Enter(Phase p, double t, RetractCause cause, std::string detail) {
  if (p == Phase::kRetracting) {
    hold_target_m_ = backend_.MeasuredPositionM() - config_.retract_distance_m;
    ++retractions_;
    cause_ = cause;
  } else if (p == Phase::kIdle) {
    hold_target_m_ = backend_.MeasuredPositionM();
    cause_ = RetractCause::kNone;
  }
  phase_ = p;
  transitions_.push_back({t, p, cause, std::move(detail)});
}

}  // namespace beatsync::robot
