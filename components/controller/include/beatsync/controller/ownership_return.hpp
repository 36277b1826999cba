// When a (re)started primary controller takes robot/command back from the hot standby.
//
// robot/command has exclusive ownership: the robot applies the strongest live writer. A primary
// that starts while the standby commands the robot has a cold law (its state estimate starts
// at the robot's position, at rest): taking the command at once stepped it by 2.5 A in the
// kill-primary drill (deploy/drills/kill-primary.yaml), against the law's own 1 A steps. So
// the primary starts below the standby's strength and computes its commands on the same
// inputs; once `agree_cycles` of them in a row agree with what the robot applied (within
// `tolerance_a`), it raises its strength and the command passes back without a step. If no
// other controller commands the robot (the robot applies this one's commands, or none), it owns
// the command at once.
#pragma once

#include <string>

#include "beatsync/common/config.hpp"

namespace beatsync::control {

struct OwnershipReturnConfig {
  int agree_cycles = 50;     // consecutive agreeing cycles before taking the command back
  double tolerance_a = 0.1;  // |own command - the applied one| that counts as agreeing, A
  static void Describe(config::Schema<OwnershipReturnConfig>& s);
};

class OwnershipReturn {
 public:
  OwnershipReturn(std::string self, OwnershipReturnConfig config) : self_(std::move(self)), config_(config) {}
  // A robot state: the command it applied and whose it was (empty: none yet). Returns true
  // once this controller should own the command (it stays true).
  bool OnState(const std::string& applied_source, double applied_a);
  // This controller's command of this cycle (the one the next state's applied command answers).
  void OnOwnCommand(double current_a) {
    last_own_a_ = current_a;
    have_own_ = true;
  }
  bool owning() const { return owning_; }
  int agreeing() const { return agreeing_; }

 private:
  std::string self_;
  OwnershipReturnConfig config_;
  double last_own_a_ = 0;
  bool have_own_ = false;
  bool owning_ = false;
  int agreeing_ = 0;
};

// Which controller writes haptic/feedback: the one whose command the robot applies, so the
// surgeon's feedback survives a takeover. While the robot commands the tool itself (it holds
// or retracts it: robot::IsRobotsOwnCommandSource), the controller whose command it applied
// last goes on writing, so the surgeon feels the retraction and reads its mode; before the
// robot has applied any controller's command, the primary writes.
class FeedbackTurn {
 public:
  FeedbackTurn(std::string self, bool primary) : self_(std::move(self)), primary_(primary) {}
  // A robot state's command source. Returns true when this controller writes the feedback.
  bool OnState(const std::string& applied_source);
  const std::string& last_controller() const { return last_controller_; }

 private:
  std::string self_;
  bool primary_;
  std::string last_controller_;  // the last controller whose command the robot applied
};

}  // namespace beatsync::control
