// The drive the robot node commands, whatever it is: this is where a real drive plugs in (as
// ros2_control's hardware interface does). The node's supervisor (supervisor.hpp) talks to a
// Backend only; the simulated plant is the one implementation here. A hardware backend reads
// its encoder and current sensor and writes its amplifier's set-point in the same calls.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "beatsync/robot/plant.hpp"

namespace beatsync::robot {

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  // Brings the drive to time t (s, the run clock). The simulated plant integrates up to t with
  // the input in force; real hardware has nothing to do (its time passes by itself).
  virtual void AdvanceTo(double t_s) = 0;
  // The input (A for the voice coil, N for a force-driven axis) held from now on.
  virtual void Apply(double input) = 0;
  virtual double MeasuredPositionM() = 0;  // encoder now
  virtual double VelocityMS() const = 0;
  // The integral of the input the drive actually applied since it started (A s): the difference
  // over a period is that period's mean current, however late the period's end came.
  virtual double AppliedIntegral() const = 0;
  virtual double AppliedInput() const = 0;  // applied now (after the drive's delay and saturation)
  virtual double TimeS() const = 0;         // how far the drive has advanced
};

// The continuous plant (plant.hpp's SimulatedRobot, RK4) behind the Backend interface.
class SimulatedBackend : public Backend {
 public:
  SimulatedBackend(const PlantConfig& plant, std::uint64_t seed, double initial_position_m)
      : robot_(plant, seed, initial_position_m) {}
  std::string name() const override { return "sim"; }
  void AdvanceTo(double t_s) override;
  void Apply(double input) override { input_ = input; }
  double MeasuredPositionM() override { return robot_.MeasuredPosition(); }
  double VelocityMS() const override { return robot_.velocity_m_s(); }
  double AppliedIntegral() const override { return robot_.applied_integral(); }
  double AppliedInput() const override { return robot_.applied_input(); }
  double TimeS() const override { return t_; }
  double true_position_m() const { return robot_.position_m(); }

 private:
  SimulatedRobot robot_;
  bool started_ = false;
  double t_ = 0, input_ = 0;
};

}  // namespace beatsync::robot
