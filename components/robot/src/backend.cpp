#include "beatsync/robot/backend.hpp"

#include <algorithm>

namespace beatsync::robot {

void SimulatedBackend::AdvanceTo(double t_s) {
  if (!started_) {  // the drive's time starts at its first call
    t_ = t_s;
    started_ = true;
    return;
  }
  if (t_s > t_) robot_.Step(input_, t_s - t_);
  t_ = std::max(t_, t_s);
}

}  // namespace beatsync::robot
