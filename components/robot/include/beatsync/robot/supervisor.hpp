// The robot's own supervision, on plain structs and explicit time: whether it follows
// robot/command, holds or retracts, and what it reports. It follows commands only while the
// safety monitor says TRACKING (unless told not to care); it retracts on a local position loop
// when the monitor says otherwise, when safety/mode falls silent, or when no command arrives
// within the watchdog, without waiting for anyone. Mode excitation runs a system-identification
// experiment instead. The node (robot/node.cpp) only wires this to DDS and the clock.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "beatsync/robot/backend.hpp"
#include "beatsync/robot/excitation.hpp"
#include "beatsync/robot/plant.hpp"

namespace beatsync::robot {

enum class Phase { kIdle, kFollowing, kRetracting, kExcitation };

// robot/state's command_source while the robot commands the tool itself: holding or retracting
// it on its own position loop, or running the sysid excitation. Any other source is a writer of
// robot/command (a controller's source_id).
inline constexpr const char* kOwnCommandSource = "robot";
inline constexpr const char* kExcitationCommandSource = "excitation";
bool IsRobotsOwnCommandSource(const std::string& source);

const char* ToString(Phase p);

// Why the robot retracted; the re-arm rule decides on this.
enum class RetractCause {
  kNone,
  kSafetyMode,        // the monitor said something other than TRACKING
  kSafetyModeSilent,  // safety/mode missed its deadline or lost liveliness
  kWatchdog,          // no robot/command within watchdog_s while following
};
const char* ToString(RetractCause c);

struct SupervisorConfig {
  bool excitation_mode = false;      // run the sysid experiment instead of following
  double watchdog_s = 0.05;          // no command for this long while following: retract
  bool follow_safety_mode = true;    // follow commands only while safety/mode is TRACKING
  double retract_distance_m = 0.01;  // retract this far back from where the tool was
  double hold_bandwidth_hz = 2.0;    // the local hold/retract position loop's bandwidth
  double max_command_age_s = 0.1;    // a command computed on a state older than this on arrival is not applied
  ExcitationConfig excitation;       // the experiment of excitation_mode
};

struct RobotCommandIn {
  double current_a = 0;              // the law's input (A or N)
  std::uint64_t seq = 0;
  std::int64_t received_ns = 0;
  // The robot/state it was computed on: that state's stamp_acquired_ns, on this robot's own
  // clock (0: unknown, taken as fresh). A command older than max_command_age_s on arrival (a
  // controller's write held up, then sent) is not applied and does not feed the watchdog.
  std::int64_t state_acquired_ns = 0;
  std::string source;                // the writer (which controller)
};

// What the robot reports at a tick (robot/state).
struct RobotStateOut {
  double position_m = 0, velocity_m_s = 0;
  double current_a = 0;              // mean applied input over the period that just ended
  double command_current_a = 0;      // the input in force now
  std::uint64_t command_seq = 0;
  std::int64_t command_received_ns = 0;
  bool retracting = false;
  std::string command_source = kOwnCommandSource;
};

// A change of phase, for the node to log.
struct Transition {
  double t_s = 0;
  Phase to = Phase::kIdle;
  RetractCause cause = RetractCause::kNone;
  std::string detail;
};

class Supervisor {
 public:
  // `backend` must outlive the supervisor. The local loop's sign and gain come from `plant`.
  Supervisor(const SupervisorConfig& config, const PlantConfig& plant, Backend& backend);

  void OnCommand(double t_s, const RobotCommandIn& command);
  // The monitor's newest mode: tracking or not, and why (for the log).
  void OnSafetyMode(double t_s, bool tracking, const std::string& reason);
  // safety/mode went silent (deadline missed, liveliness lost): treated as "not tracking".
  void OnSafetyModeSilent(double t_s, const std::string& what);
  // One tick at t: the watchdog, the local loop, and the state to publish.
  RobotStateOut Tick(double t_s);

  Phase phase() const { return phase_; }
  RetractCause retract_cause() const { return cause_; }
  bool tracking_allowed() const { return !config_.follow_safety_mode || safety_tracking_; }
  std::uint64_t commands() const { return commands_; }
  // Commands not applied: computed on a state older than max_command_age_s when they arrived.
  std::uint64_t stale_commands() const { return stale_commands_; }
  int retractions() const { return retractions_; }
  bool excitation_done(double t_s) const;
  // The transitions since the last call, oldest first.
  std::vector<Transition> TakeTransitions();

 private:
  void Enter(Phase p, double t_s, RetractCause cause, std::string detail);
  void SafetyNotTracking(double t_s, RetractCause cause, const std::string& reason);

  SupervisorConfig config_;
  double input_limit_;
  Backend& backend_;
  double sign_;
  double kp_;
  Excitation excitation_;
  double excitation_start_ = -1;
  Phase phase_ = Phase::kIdle;
  RetractCause cause_ = RetractCause::kNone;
  double hold_target_m_;
  double u_ = 0;
  std::optional<double> last_tick_t_;  // the previous tick, for the mean current over a period
  double last_tick_integral_ = 0;
  double last_command_t_ = -1e300;
  bool safety_tracking_ = false;
  std::uint64_t command_seq_ = 0, commands_ = 0, stale_commands_ = 0;
  std::int64_t command_received_ns_ = 0;
  std::string command_source_ = kOwnCommandSource;
  int retractions_ = 0;
  std::vector<Transition> transitions_;
};

}  // namespace beatsync::robot
