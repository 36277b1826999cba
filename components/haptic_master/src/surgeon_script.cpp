#include "beatsync/haptic_master/surgeon_script.hpp"

#include <algorithm>

namespace beatsync::haptic {

namespace {
// Minimum-jerk profile s(x) = 10x^3 - 15x^4 + 6x^5 on [0, 1], and its derivative.
double MinJerk(double x) { return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x); }
double MinJerkRate(double x) { return 30.0 * x * x * (1.0 - x) * (1.0 - x); }
}  // namespace

void SurgeonMove::Describe(config::Schema<SurgeonMove>& s) {
  s.Field("t_s", &SurgeonMove::t_s, "when the move starts, s", config::NonNegative());
  s.Field("target_mm", &SurgeonMove::target_mm, "offset to reach, mm", config::InRange(-100.0, 100.0));
  s.Field("move_s", &SurgeonMove::move_s, "duration of the move, s (smooth, minimum jerk)", config::InRange(0.01, 60.0));
}

void SurgeonScriptConfig::Describe(config::Schema<SurgeonScriptConfig>& s) {
  s.Field("initial_offset_mm", &SurgeonScriptConfig::initial_offset_mm, "tool offset from the POI at t = 0, mm",
          config::InRange(-100.0, 100.0));
  s.List("moves", &SurgeonScriptConfig::moves, "approach, hold and purposeful moves");
}

SurgeonScript::SurgeonScript(const SurgeonScriptConfig& config)
    : initial_(config.initial_offset_mm), moves_(config.moves) {
  std::stable_sort(moves_.begin(), moves_.end(), [](const SurgeonMove& a, const SurgeonMove& b) { return a.t_s < b.t_s; });
}

double SurgeonScript::OffsetMm(double t) const {
  double from = initial_;
  for (const SurgeonMove& m : moves_) {
    if (t < m.t_s) return from;
    if (t < m.t_s + m.move_s) return from + (m.target_mm - from) * MinJerk((t - m.t_s) / m.move_s);
    from = m.target_mm;
  }
  return from;
}

double SurgeonScript::VelocityMmS(double t) const {
  double from = initial_;
  for (const SurgeonMove& m : moves_) {
    if (t < m.t_s) return 0.0;
    if (t < m.t_s + m.move_s) return (m.target_mm - from) * MinJerkRate((t - m.t_s) / m.move_s) / m.move_s;
    from = m.target_mm;
  }
  return 0.0;
}

}  // namespace beatsync::haptic
