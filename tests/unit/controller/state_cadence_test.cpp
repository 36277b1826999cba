#include "beatsync/controller/state_cadence.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "beatsync/controller/tracking_law.hpp"
#include "beatsync/robot/plant.hpp"

namespace beatsync::control {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(StateCadence, CountsPeriodsFromTheStampsAndSkipsAStateWithinHalfAPeriod) {
  StateCadence cadence(0.01, 5);
  EXPECT_EQ(cadence.PeriodsAt(1000 * kMs), 1);  // the first state
  EXPECT_EQ(cadence.PeriodsAt(1010 * kMs), 1);
  EXPECT_EQ(cadence.PeriodsAt(1021 * kMs), 1);  // a millisecond late: still one period
  // A stalled tick served 39 ms after the last, the next one with it, then the grid again.
  EXPECT_EQ(cadence.PeriodsAt(1060 * kMs), 4);
  EXPECT_EQ(cadence.PeriodsAt(1061 * kMs), 0);
  EXPECT_EQ(cadence.PeriodsAt(1064 * kMs), 0);  // 4 ms: under half a period after 1060
  EXPECT_EQ(cadence.PeriodsAt(1070 * kMs), 1);  // counted from 1060, the state acted on
  EXPECT_EQ(cadence.PeriodsAt(1065 * kMs), 0);  // stamped before the last acted on
  EXPECT_EQ(cadence.PeriodsAt(1120 * kMs), 5);  // at the limit
  EXPECT_EQ(cadence.PeriodsAt(1190 * kMs), 1);  // 7 periods: beyond it, one
  EXPECT_EQ(cadence.skipped(), 3u);
}

// The closed loop on the continuous plant, its states as a stalled robot's tick schedule gives
// them: once a second the robot's tick is held up 29 ms, then served with the next one 0.5 ms
// later, the command held all the while. LQ-MPC on a 1 Hz, 5 mm sine. Taking each state as one
// period, the law swings its input between the limits after each stall and its error grows by
// more than an order of magnitude; counting the periods (StateCadence) it stays near the regular loop's.
struct StalledLoop {
  double worst_error_m = 0;
  int saturated = 0;
};

StalledLoop RunStalledLoop(bool count_periods, bool stalls) {
  TrackingLawConfig c;
  c.law = LawKind::kRhmpc;
  c.rhmpc.horizon = 20;
  c.rhmpc.q_output = 1e7;
  robot::PlantConfig plant;
  plant.position_noise_m = 0.0;
  const double dt = 0.01;
  TrackingLaw law(c, plant, plant, dt, 0.0);
  robot::SimulatedRobot robot(plant, 1, 0.0);
  StateCadence cadence(dt, 5);
  std::vector<double> states;  // when the robot's states come, s
  for (int k = 0; k < 600; ++k) {
    if (stalls && k % 100 == 50) {
      // Ticks k+1 .. k+3 held up: k+1 served at k+3.9 (late), k+4 with it at k+3.95, then the grid.
      states.push_back((k + 3.9) * dt);
      states.push_back((k + 3.95) * dt);
      k += 3;
      continue;
    }
    states.push_back(k * dt);
  }
  StalledLoop out;
  double u = 0;
  for (const double t : states) {
    robot.Step(u, t - robot.time_s());
    LawInputs in;
    in.measured_position_m = robot.position_m();
    in.poi_m = [&](double o) { return 0.005 * std::sin(2 * M_PI * (t + o)); };
    in.applied_last_input = robot.applied_input();
    if (count_periods) {
      in.periods = cadence.PeriodsAt(static_cast<std::int64_t>(std::llround(t * 1e9)));
      if (in.periods == 0) continue;  // no cycle: the command in force stays
    }
    u = law.Update(in);
    if (t > 2.0) {
      out.worst_error_m = std::max(out.worst_error_m, std::fabs(robot.position_m() - in.poi_m(0)));
      out.saturated += std::fabs(u) >= plant.input_limit;
    }
  }
  return out;
}

TEST(StateCadence, ALawCountingThePeriodsRidesThroughARobotsStalledTicks) {
  const StalledLoop regular = RunStalledLoop(true, false);
  const StalledLoop counted = RunStalledLoop(true, true);
  const StalledLoop one_each = RunStalledLoop(false, true);
  std::printf("worst error: regular %.3f mm, stalled and counted %.3f mm, stalled and one period each %.3f mm; saturated %d %d %d\n",
              regular.worst_error_m * 1e3, counted.worst_error_m * 1e3, one_each.worst_error_m * 1e3, regular.saturated,
              counted.saturated, one_each.saturated);
  EXPECT_LT(counted.worst_error_m, 2 * regular.worst_error_m + 0.2e-3);
  EXPECT_GT(one_each.worst_error_m, 10 * counted.worst_error_m);
  EXPECT_EQ(counted.saturated, 0);
  EXPECT_GT(one_each.saturated, 0);
}

}  // namespace
}  // namespace beatsync::control
