// Identification experiments: the excitation current the robot applies (on top of a weak
// stabilising position loop, since the plant integrates) while robot/command and robot/state
// are recorded.
#pragma once

#include <cstdint>
#include <vector>

#include "beatsync/common/config.hpp"

namespace beatsync::robot {

enum class ExcitationKind { kChirp, kMultisine, kPrbs };

struct ExcitationConfig {
  ExcitationKind kind = ExcitationKind::kMultisine;
  double amplitude_a = 0.3;       // peak excitation current (kept within the actuator limit)
  double f_min_hz = 0.5;          // lowest frequency (chirp start, multisine lowest line)
  double f_max_hz = 40.0;         // highest frequency
  double duration_s = 60.0;
  double prbs_bit_s = 0.005;      // PRBS bit length
  int multisine_lines = 30;       // log-spaced lines with Schroeder phases
  double hold_gain_a_per_m = 20.0;  // the stabilising position loop: u += -gain * sign * y
  std::int64_t seed = 1;
  static void Describe(config::Schema<ExcitationConfig>& s);
};

class Excitation {
 public:
  explicit Excitation(const ExcitationConfig& config);
  // The excitation current at t (0 outside [0, duration]).
  double At(double t_s) const;
  // What the experiment applies at t with the tool at position_m: the excitation on top of the
  // weak position loop that keeps the integrating plant in its stroke. sign: the actuator's
  // convention (the sign of robot::VelocityGain). Before saturation.
  double CommandAt(double t_s, double position_m, double sign) const {
    return At(t_s) - sign * config_.hold_gain_a_per_m * position_m;
  }

 private:
  ExcitationConfig config_;
  std::vector<double> freqs_, phases_;
  std::vector<std::int8_t> bits_;
  double scale_ = 1.0;
};

}  // namespace beatsync::robot
