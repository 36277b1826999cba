// The approach after the robot re-engages the tool.
//
// While the robot holds or retracts the tool on its own loop, the law's commands are not
// applied; when the robot applies a controller's command again, the tool is the retraction
// (10 mm) or more behind the surgeon's reference. Aimed at that reference at once, the law ran
// the tool in at its current limit (-3 A for 60 ms, 270 mm/s, in deploy/drills/stop-predictor.yaml),
// and a 30 ms host stall in that approach, the last command held, carried the tool 2.4 mm past
// the tissue. So the law aims short of the reference by the standoff the tool had at the last
// state the robot held it, and the standoff closes at `closing_speed_m_s`: the tool moves with
// the POI from the start and comes in at that speed relative to it, so that a stall of T
// costs about closing_speed x T of the surgeon's offset. Toward the tissue is + (the robot
// retracts in -: robot/supervisor.hpp). Both controllers compute it from the same robot/state
// stream, so the standby stays in step with the primary through an approach.
#pragma once

#include "beatsync/common/config.hpp"

namespace beatsync::control {

struct ApproachConfig {
  double closing_speed_m_s = 0.03;  // how fast the standoff closes after a re-engagement, m/s
  static void Describe(config::Schema<ApproachConfig>& s);
};

class Approach {
 public:
  explicit Approach(ApproachConfig config) : config_(config) {}
  // A robot state at t_s: whether the robot commands the tool itself (holds, retracts, or has
  // applied no controller's command yet), the tool's position and the reference the law would
  // aim at now (surgeon offset + POI), m.
  void OnState(double t_s, bool robot_holds_tool, double tool_m, double reference_m);
  // How far short of the reference the law aims at t_s (>= 0, m): the standoff at the last
  // state the robot held the tool, less closing_speed x the time since; 0 before any state.
  double StandoffAt(double t_s) const;

 private:
  ApproachConfig config_;
  double held_t_s_ = 0;         // the last state at which the robot held the tool
  double held_standoff_m_ = 0;  // reference - tool then (0 if the tool was at or past it)
};

}  // namespace beatsync::control
