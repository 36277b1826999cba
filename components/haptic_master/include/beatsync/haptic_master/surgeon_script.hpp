// The scripted surgeon: the offset the surgeon commands between the tool and the POI over
// time: approach, hold, purposeful moves, each a minimum-jerk move (Flash & Hogan 1985).
// The simulator's scenarios, the bench and the haptic master's script source share this.
#pragma once

#include <vector>

#include "beatsync/common/config.hpp"

namespace beatsync::haptic {

// One phase of the script: move the offset to target_mm over move_s, then hold.
struct SurgeonMove {
  double t_s = 0.0;        // when the move starts
  double target_mm = 0.0;  // offset reached at the end
  double move_s = 1.0;     // duration
  static void Describe(config::Schema<SurgeonMove>& s);
};

struct SurgeonScriptConfig {
  double initial_offset_mm = -20.0;   // tool starts this far from the POI (negative: away)
  std::vector<SurgeonMove> moves;     // approach, hold, purposeful moves
  static void Describe(config::Schema<SurgeonScriptConfig>& s);
};

class SurgeonScript {
 public:
  explicit SurgeonScript(const SurgeonScriptConfig& config);
  double OffsetMm(double t_s) const;
  double VelocityMmS(double t_s) const;

 private:
  double initial_;
  std::vector<SurgeonMove> moves_;
};

}  // namespace beatsync::haptic
