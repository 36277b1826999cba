// The robot plants and their discretisations (no DDS).
//
// Voice-coil actuator (paper 000 eq. 24): theta / I = Kt / ((L s + R)(J s + B) s), with
// L = 1.05e-3 H, R = 3.5 ohm, Kt = 6.1 and J = -0.5264, B = -16.2547 as identified (both
// negative: the actuator's sign convention, i.e. J = 0.5264, B = 16.2547 with the gain negated).
// States x = [theta, theta', theta''], input the drive current command (A), output theta (m).
//
// PHANToM-like axis (paper 002 sec. V-A, one axis of a PHANToM Premium 1.5): m x'' + b x' +
// Fc sgn(x') = F, states [x, x'], input the tip force (N). Parameters from the device's
// specification: 75 g apparent tip mass, 0.04 N back-drive friction, 8.5 N peak force.
#pragma once

#include <Eigen/Dense>

#include <cstdint>
#include <random>

#include <string>
#include <vector>

#include "beatsync/common/config.hpp"

namespace beatsync::robot {

// A transfer function num(s)/den(s), coefficients highest power first.
struct TransferFunction {
  std::vector<double> num, den;
};

// A discrete transfer function in z^-1: num[0] + num[1] z^-1 + ..., den[0] = 1.
struct DiscreteTransferFunction {
  std::vector<double> num, den;
  double ts = 0;
};

struct StateSpace {
  Eigen::MatrixXd A, B, C;
  double D = 0;
};

enum class Discretization { kTustin, kZoh };

struct VoiceCoilParams {
  double L = 1.05e-3;     // coil inductance, H
  double R = 3.5;         // coil resistance, ohm
  double Kt = 6.1;        // back-EMF / force constant
  double J = -0.5264;     // identified "inertia" (paper 000, sign convention of the actuator)
  double B = -16.2547;    // identified damping
  static void Describe(config::Schema<VoiceCoilParams>& s);
};

struct PhantomAxisParams {
  double mass_kg = 0.075;          // apparent mass at the tip
  double damping_ns_m = 0.5;       // viscous damping
  double coulomb_n = 0.04;         // back-drive friction
  double friction_smoothing_m_s = 1e-4;  // tanh(v / this) for sgn(v): smooth for the integrator
  static void Describe(config::Schema<PhantomAxisParams>& s);
};

enum class PlantModel { kVoiceCoil, kPhantomAxis };

// A plant file (config/plant/*.yaml): what the simulated robot integrates and what the
// controllers design against. sysid writes the voice-coil section and the discretisation.
struct PlantConfig {
  std::string name = "voice-coil";
  PlantModel model = PlantModel::kVoiceCoil;
  VoiceCoilParams voice_coil;
  PhantomAxisParams phantom;
  double input_limit = 3.0;        // actuator saturation, |u| <= this (A or N)
  double input_delay_s = 0.0;      // transport delay from command to actuator
  double position_noise_m = 1e-6;  // encoder / potentiometer noise sd
  double integration_step_s = 1e-4;  // RK4 step of the simulated robot
  // The discretisation the controllers use (written by sysid; recomputed if empty).
  double design_ts_s = 0.01;
  Discretization design_method = Discretization::kTustin;
  std::vector<double> design_num;  // z^-1 coefficients
  std::vector<double> design_den;
  static void Describe(config::Schema<PlantConfig>& s);
};

// Loads config/plant/NAME.yaml (or a path); throws config::ConfigError.
PlantConfig LoadPlant(const std::string& name_or_file, const std::string& config_dir);

TransferFunction VoiceCoilTransferFunction(const VoiceCoilParams& p);
StateSpace VoiceCoilStateSpace(const VoiceCoilParams& p);
StateSpace PhantomAxisLinearStateSpace(const PhantomAxisParams& p);  // friction left out
StateSpace PlantStateSpace(const PlantConfig& plant);                // linear design model

// Bilinear (Tustin) substitution s = (2/Ts)(z - 1)/(z + 1) on a transfer function.
DiscreteTransferFunction Tustin(const TransferFunction& tf, double ts);
// Zero-order-hold discretisation of a state-space model: [Ad Bd; 0 I] = expm([A B; 0 0] Ts).
StateSpace ZohStateSpace(const StateSpace& ss, double ts);
// Tustin on a state-space model (same result as Tustin on its transfer function).
StateSpace TustinStateSpace(const StateSpace& ss, double ts);
// The transfer function of a discrete state-space model, in z^-1 with den[0] = 1.
DiscreteTransferFunction ToTransferFunction(const StateSpace& ss, double ts);
DiscreteTransferFunction Discretize(const PlantConfig& plant, double ts, Discretization method);
// Steady-state velocity per unit input of the plant: its sign is the actuator's convention.
double VelocityGain(const PlantConfig& plant);

// The simulated robot: integrates the continuous plant (never a controller's discrete
// model) with RK4 at integration_step_s, with actuator saturation, transport delay and
// position measurement noise. Pure: time advances only through Step.
class SimulatedRobot {
 public:
  SimulatedRobot(const PlantConfig& plant, std::uint64_t seed, double initial_position_m = 0.0);
  // Applies command u (held, after the transport delay) for dt seconds.
  void Step(double u, double dt);
  double position_m() const { return x_(0); }
  double velocity_m_s() const { return x_(1); }
  // Position as the encoder reports it (with noise).
  double MeasuredPosition();
  // The input the actuator actually applied last (after delay and saturation).
  double applied_input() const { return applied_; }
  // The integral of the applied input since the start, A s: the difference between two times
  // over their interval is the mean current a drive's integrating current sensor reports for
  // it, exact however long the interval (a late tick, a frozen host) and however many delayed
  // commands took effect inside it.
  double applied_integral() const { return applied_integral_; }
  double time_s() const { return t_; }

 private:
  // The state in a fixed-size vector (voice coil: theta, theta', theta''; PHANToM: x, x', 0),
  // so the RK4 inner loop allocates nothing.
  Eigen::Vector3d Derivative(const Eigen::Vector3d& x, double u) const;

  PlantConfig plant_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  double t_ = 0;
  double applied_ = 0;
  double applied_integral_ = 0;
  std::vector<std::pair<double, double>> pending_;  // (time it takes effect, command)
  std::mt19937_64 rng_;
};

}  // namespace beatsync::robot
