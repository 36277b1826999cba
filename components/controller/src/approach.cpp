#include "beatsync/controller/approach.hpp"

#include <algorithm>

namespace beatsync::control {

void ApproachConfig::Describe(config::Schema<ApproachConfig>& s) {
  s.Field("closing_speed_m_s", &ApproachConfig::closing_speed_m_s,
          "after the robot re-engages, the law aims short of the reference by the tool's standoff then, closing at this speed, m/s",
          config::InRange(1e-4, 10.0));
}

void Approach::OnState(double t_s, bool robot_holds_tool, double tool_m, double reference_m) {
  if (!robot_holds_tool) return;
  held_t_s_ = t_s;
  held_standoff_m_ = std::max(0.0, reference_m - tool_m);
}

double Approach::StandoffAt(double t_s) const {
  return std::max(0.0, held_standoff_m_ - config_.closing_speed_m_s * std::max(0.0, t_s - held_t_s_));
}

}  // namespace beatsync::control
