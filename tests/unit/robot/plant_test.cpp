#include "beatsync/robot/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace beatsync::robot {
namespace {

// Relative agreement to four significant digits.
void Expect4(double actual, double expected) {
  EXPECT_NEAR(actual, expected, 5e-5 * std::fabs(expected) + 1e-12) << actual << " vs " << expected;
}

TEST(VoiceCoil, TustinAt10msIsPaper000Eq25) {
  // docs/algorithms.md: numerator -6.7643e-5, -2.0293e-4, -2.0293e-4, -6.7643e-5;
  // denominator 1, -0.8457, -0.8039, +0.6496 (the paper prints 0.6469, a transposed digit).
  const auto d = Tustin(VoiceCoilTransferFunction(VoiceCoilParams{}), 0.01);
  ASSERT_EQ(d.num.size(), 4u);
  ASSERT_EQ(d.den.size(), 4u);
  Expect4(d.num[0], -6.7643e-5);
  Expect4(d.num[1], -2.0293e-4);
  Expect4(d.num[2], -2.0293e-4);
  Expect4(d.num[3], -6.7643e-5);
  EXPECT_DOUBLE_EQ(d.den[0], 1.0);
  EXPECT_NEAR(d.den[1], -0.8457, 5e-5);
  EXPECT_NEAR(d.den[2], -0.8039, 5e-5);
  EXPECT_NEAR(d.den[3], 0.6496, 5e-5);
}

TEST(VoiceCoil, TustinOnStateSpaceAgreesAndZohDiffers) {
  const VoiceCoilParams p;
  const auto a = Tustin(VoiceCoilTransferFunction(p), 0.01);
  const auto b = ToTransferFunction(TustinStateSpace(VoiceCoilStateSpace(p), 0.01), 0.01);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(b.num[i], a.num[i], 1e-9);
    EXPECT_NEAR(b.den[i], a.den[i], 1e-9);
  }
  const auto z = ToTransferFunction(ZohStateSpace(VoiceCoilStateSpace(p), 0.01), 0.01);
  EXPECT_NEAR(z.num[0], 0.0, 1e-12) << "ZOH has no direct feedthrough";
  EXPECT_GT(std::fabs(z.den[1] - a.den[1]), 1e-3) << "ZOH gives different numbers";
  // ZOH poles are exp(p Ts): 1, exp(-B/J Ts), exp(-R/L Ts).
  const double p_mech = std::exp(-p.B / p.J * 0.01), p_elec = std::exp(-p.R / p.L * 0.01);
  EXPECT_NEAR(z.den[1], -(1.0 + p_mech + p_elec), 1e-9);
}

TEST(VoiceCoil, StateSpaceMatchesTheTransferFunction) {
  // The continuous step response's velocity settles at Kt / (R B) per amp.
  PlantConfig plant;
  plant.position_noise_m = 0;
  SimulatedRobot robot(plant, 1);
  for (int i = 0; i < 100; ++i) robot.Step(0.1, 0.01);  // 1 s of 0.1 A
  EXPECT_NEAR(robot.velocity_m_s(), 0.1 * VelocityGain(plant), 1e-4);
  EXPECT_LT(VelocityGain(plant), 0.0) << "the actuator's sign convention";
}

TEST(SimulatedRobot, SaturatesDelaysAndIntegratesAccurately) {
  PlantConfig plant;
  plant.position_noise_m = 0;
  plant.input_delay_s = 0.02;
  SimulatedRobot robot(plant, 1);
  robot.Step(10.0, 0.01);
  EXPECT_DOUBLE_EQ(robot.applied_input(), 0.0) << "still inside the transport delay";
  robot.Step(10.0, 0.01);
  robot.Step(10.0, 0.01);
  EXPECT_DOUBLE_EQ(robot.applied_input(), plant.input_limit) << "saturated";
  // RK4 at 1e-4 against a finer reference over the same input.
  PlantConfig fine = plant;
  fine.integration_step_s = 1e-6;
  SimulatedRobot a(plant, 1), b(fine, 1);
  for (int i = 0; i < 50; ++i) {
    const double u = std::sin(i * 0.3);
    a.Step(u, 0.01);
    b.Step(u, 0.01);
  }
  EXPECT_NEAR(a.position_m(), b.position_m(), 1e-9);
}

TEST(SimulatedRobot, AppliedIntegralCountsEveryDelayedCommandWhereItTookEffect) {
  PlantConfig plant;
  plant.input_delay_s = 0.0025;
  SimulatedRobot robot(plant, 1);
  robot.Step(1.0, 0.001);  // [0, 1) ms: 0 A; 1 A due at 2.5 ms
  robot.Step(2.0, 0.001);  // [1, 2) ms: 0 A; 2 A due at 3.5 ms
  EXPECT_NEAR(robot.applied_integral(), 0.0, 1e-15);
  // One long interval, [2, 5) ms, as after a late tick, with -1 A due at 4.5 ms:
  // 0 A for 0.5 ms, 1 A for 1 ms, 2 A for 1 ms, -1 A for 0.5 ms.
  robot.Step(-1.0, 0.003);
  EXPECT_NEAR(robot.applied_integral(), 1e-3 * (1.0 * 1.0 + 2.0 * 1.0 - 1.0 * 0.5), 1e-12);
  // Saturation counts too.
  PlantConfig direct = plant;
  direct.input_delay_s = 0;
  SimulatedRobot d(direct, 1);
  d.Step(100.0, 0.002);
  EXPECT_NEAR(d.applied_integral(), direct.input_limit * 0.002, 1e-12);
}

TEST(PhantomAxis, CoulombFrictionHoldsSmallForces) {
  PlantConfig plant = LoadPlant("phantom-axis", testing::ConfigDir());
  plant.position_noise_m = 0;
  SimulatedRobot robot(plant, 1);
  for (int i = 0; i < 2000; ++i) robot.Step(0.5 * plant.phantom.coulomb_n, 0.0005);
  EXPECT_LT(std::fabs(robot.velocity_m_s()), 1e-3) << "a force below the friction barely moves it";
  SimulatedRobot pushed(plant, 1);
  for (int i = 0; i < 2000; ++i) pushed.Step(0.2, 0.0005);
  EXPECT_NEAR(pushed.velocity_m_s(), (0.2 - plant.phantom.coulomb_n) / plant.phantom.damping_ns_m, 0.02);
}

TEST(PlantFile, LoadsAndRejectsBadValues) {
  const PlantConfig v = LoadPlant("voice-coil", testing::ConfigDir());
  EXPECT_EQ(v.model, PlantModel::kVoiceCoil);
  EXPECT_DOUBLE_EQ(v.voice_coil.J, -0.5264);
  const std::string bad = testing::WriteTempFile("p.yaml", "name: x\nvoice_coil:\n  J: 0.5\n  B: -16\n");
  EXPECT_THROW(LoadPlant(bad, testing::ConfigDir()), config::ConfigError);
  const std::string den = testing::WriteTempFile("d.yaml", "name: x\ndesign_num: [1]\ndesign_den: [2, 1]\n");
  EXPECT_THROW(LoadPlant(den, testing::ConfigDir()), config::ConfigError);
}

}  // namespace
}  // namespace beatsync::robot
