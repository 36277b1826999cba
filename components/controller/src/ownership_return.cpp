#include "beatsync/controller/ownership_return.hpp"

#include <cmath>

#include "beatsync/robot/supervisor.hpp"

namespace beatsync::control {

void OwnershipReturnConfig::Describe(config::Schema<OwnershipReturnConfig>& s) {
  s.Field("agree_cycles", &OwnershipReturnConfig::agree_cycles,
          "consecutive cycles whose command agrees with the applied one before taking the command back",
          config::IntInRange(0, 100000));
  s.Field("tolerance_a", &OwnershipReturnConfig::tolerance_a, "|own - applied command| that counts as agreeing, A",
          config::InRange(0.0, 10.0));
}

bool OwnershipReturn::OnState(const std::string& applied_source, double applied_a) {
  if (owning_) return true;
  if (applied_source.empty() || applied_source == self_) {
    owning_ = true;  // no one else commands the robot: nothing to step from
    return true;
  }
  if (!have_own_) return false;
  agreeing_ = std::fabs(last_own_a_ - applied_a) <= config_.tolerance_a ? agreeing_ + 1 : 0;
  owning_ = agreeing_ >= config_.agree_cycles;
  return owning_;
}

bool FeedbackTurn::OnState(const std::string& applied_source) {
  if (!applied_source.empty() && !robot::IsRobotsOwnCommandSource(applied_source)) last_controller_ = applied_source;
  return last_controller_.empty() ? primary_ : last_controller_ == self_;
}

}  // namespace beatsync::control
