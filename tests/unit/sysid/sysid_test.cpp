#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "beatsync/bench/track.hpp"
#include "beatsync/sysid/fit.hpp"
#include "test_support.hpp"

namespace beatsync::sysid {
namespace {

robot::PlantConfig Plant(double J, double B) {
  robot::PlantConfig p = robot::LoadPlant("voice-coil", testing::ConfigDir());
  p.voice_coil.J = J;
  p.voice_coil.B = B;
  return p;
}

Record Experiment(double J, double B, double noise_pct, double duration = 20, std::uint64_t seed = 1) {
  robot::ExcitationConfig e;
  e.duration_s = duration;
  return SimulateExperiment(Plant(J, B), e, 1000, noise_pct, seed);
}

TEST(OutputError, WithinOnePercentAtOnePercentNoiseForSeveralPlants) {
  // Both sign conventions, and other inertias and dampings.
  for (auto [J, B] : std::vector<std::pair<double, double>>{{-0.5264, -16.2547}, {0.5264, 16.2547}, {-0.3, -25.0}, {1.2, 9.0}}) {
    SCOPED_TRACE(std::to_string(J) + ", " + std::to_string(B));
    const Record r = Experiment(J, B, 1.0);
    robot::VoiceCoilParams start = Plant(J, B).voice_coil;
    start.J *= 1.3;  // start away from the truth
    start.B *= 0.8;
    const FitResult f = FitOutputError(r, start, FitOptions{});
    EXPECT_NEAR(f.params.J, J, 0.01 * std::fabs(J));
    EXPECT_NEAR(f.params.B, B, 0.01 * std::fabs(B));
    EXPECT_GT(f.J_sd, 0.0);
    EXPECT_LT(f.J_sd, 0.01 * std::fabs(J));
    EXPECT_LT(f.nrmse_pct, 3.0);
    EXPECT_GT(f.vaf_pct, 99.0);
  }
}

TEST(OutputError, WithinOnePercentWhenTheTicksComeLate) {
  // A real-time loop's ticks are late by tens of microseconds (exponential, mean 60 us, as the
  // robot node on a VM). With the drive's 20 ms delay a command then takes effect a little
  // before or after a tick; the current the robot reports is the mean over the period that
  // ended at the tick, so the fit is unbiased. (Reporting the input in force at the tick put the
  // change in the wrong period half of the time and biased J by ~2 %.)
  const double J = -0.5264, B = -16.2547;
  robot::ExcitationConfig e;
  e.duration_s = 20;
  const Record r = SimulateExperiment(Plant(J, B), e, 1000, 1.0, 4, 60e-6);
  bool irregular = false;
  for (std::size_t k = 1; k < r.size(); ++k) irregular |= std::fabs(r.t_s[k] - r.t_s[k - 1] - 1e-3) > 1e-5;
  EXPECT_TRUE(irregular);
  const FitResult f = FitOutputError(r, Plant(J, B).voice_coil, FitOptions{});
  EXPECT_NEAR(f.params.J, J, 0.002 * std::fabs(J));
  EXPECT_NEAR(f.params.B, B, 0.002 * std::fabs(B));
  EXPECT_LT(f.nrmse_pct, 3.0);
}

TEST(OutputError, LongGapsBetweenSamplesAreIntegratedStably) {
  // A 1 kHz record of PRBS current with a 7 ms gap every half second (a host freeze; the input
  // held over it). Stepped like a 1 ms interval, a 7 ms one is outside RK4's stability region
  // for the electrical pole (h R / L = 4.7); each interval needs its own substeps.
  const double J = -0.5264, B = -16.2547;
  robot::PlantConfig plant = Plant(J, B);
  plant.input_delay_s = 0;
  plant.position_noise_m = 0;
  robot::SimulatedRobot robot(plant, 1);
  robot::ExcitationConfig e;
  e.kind = robot::ExcitationKind::kPrbs;
  const robot::Excitation excitation(e);
  const double sign = robot::VelocityGain(plant) < 0 ? -1.0 : 1.0;
  Record r;
  r.source = "gappy";
  double t = 0;
  for (int k = 0; k < 20000; ++k) {
    const double y = robot.position_m();
    const double u = excitation.CommandAt(t, y, sign);
    r.t_s.push_back(t);
    r.position_m.push_back(y);
    r.current_a.push_back(u);
    const double dt = k % 500 == 499 ? 7e-3 : 1e-3;
    robot.Step(u, dt);
    t += dt;
  }
  const FitResult f = FitOutputError(r, plant.voice_coil, FitOptions{});
  EXPECT_NEAR(f.params.J, J, 0.001 * std::fabs(J));
  EXPECT_NEAR(f.params.B, B, 0.001 * std::fabs(B));
  EXPECT_LT(f.nrmse_pct, 0.5);
}

TEST(EquationError, IsBiasedAndTheBiasGrowsWithNoise) {
  const double J = -0.5264, B = -16.2547;
  const auto known = Plant(J, B).voice_coil;
  double previous_bias = -1;
  for (double noise : {0.0, 1.0, 5.0}) {
    const LeastSquaresResult ls = FitEquationError(Experiment(J, B, noise), known, FitOptions{});
    const double bias = std::fabs(ls.J - J) / std::fabs(J);
    if (noise == 0.0) {
      EXPECT_LT(bias, 0.02) << "noise-free: nearly unbiased";
    }
    EXPECT_GT(bias, previous_bias) << "noise " << noise;
    previous_bias = bias;
  }
  EXPECT_GT(previous_bias, 0.05) << "at 5 % noise the least squares is visibly biased";
  // Output error stays unbiased at the same noise.
  const FitResult oe = FitOutputError(Experiment(J, B, 5.0), known, FitOptions{});
  EXPECT_NEAR(oe.params.J, J, 0.02 * std::fabs(J));
}

TEST(Record, BadInputsAreClearErrors) {
  auto expect = [](const std::string& text, const std::string& fragment) {
    const std::string path = testing::WriteTempFile("r.csv", text);
    try {
      Validate(LoadCsv(path));
      ADD_FAILURE() << "accepted: " << text.substr(0, 60);
    } catch (const RecordError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << "names the file: " << e.what();
    }
  };
  expect("time_s,position_m\n0,0\n", "missing column 'current_A'");
  expect("time_s,current_A,position_m\n0,1,0\n0.001,abc,0\n", ":3: column 'current_A': 'abc' is not a number");
  expect("time_s,current_A,position_m\n0,1,0\n0.001,nan,0\n", "not finite");
  expect("time_s,current_A,position_m\n0,1,0\n0.001,1,0\n", "too short");
  std::string back = "time_s,current_A,position_m\n";
  for (int i = 0; i < 1000; ++i) back += std::to_string(i == 500 ? 0.1 : i * 0.001) + ",1," + std::to_string(std::sin(i)) + "\n";
  expect(back, "time is not increasing at sample");
  std::string flat = "time_s,current_A,position_m\n";
  for (int i = 0; i < 3000; ++i) flat += std::to_string(i * 0.001) + ",0.5,0.001\n";
  expect(flat, "no excitation");
  EXPECT_THROW(LoadRecord("/nonexistent/x.csv"), RecordError);
  EXPECT_THROW(LoadRecord(testing::WriteTempFile("x.txt", "a")), RecordError);
  EXPECT_THROW(LoadRecording(testing::WriteTempFile("x.db", "not sqlite")), RecordError);
}

TEST(OutputError, AnExperimentThatDoesNotExciteTheMechanicsIsRefused) {
  // Only a very fast excitation: the mechanical pole leaves no trace; J and B cannot be
  // separated and the fit must say so rather than return a number.
  robot::ExcitationConfig e;
  e.duration_s = 10;
  e.f_min_hz = 400;
  e.f_max_hz = 450;
  e.amplitude_a = 0.01;
  e.hold_gain_a_per_m = 0;
  Record r = SimulateExperiment(Plant(-0.5264, -16.2547), e, 1000, 5.0, 3);
  EXPECT_THROW(FitOutputError(r, Plant(-0.5264, -16.2547).voice_coil, FitOptions{}), InputError);
  // And a current too small to be an excitation.
  e.f_min_hz = 1;
  e.f_max_hz = 40;
  e.amplitude_a = 1e-5;
  r = SimulateExperiment(Plant(-0.5264, -16.2547), e, 1000, 1.0, 3);
  EXPECT_THROW(FitOutputError(r, Plant(-0.5264, -16.2547).voice_coil, FitOptions{}), RecordError);
}

TEST(ClosingTheLoop, AFittedPlantTracksLikeTheTrueOne) {
  // The plant file sysid writes, loaded by the controller in the bench: the same tracking
  // error within 5 % as the true parameters.
  const Record r = Experiment(-0.5264, -16.2547, 1.0, 30);
  const FitResult f = FitOutputError(r, Plant(-0.45, -14.0).voice_coil, FitOptions{});
  robot::PlantConfig fitted = Plant(f.params.J, f.params.B);
  const sim::Scenario sc = sim::LoadScenario("bowthorpe2016-us", testing::ConfigDir(), {"duration_s=20"});
  const bench::World world = bench::LoadWorld(sc, testing::ConfigDir());
  const robot::PlantConfig truth = Plant(-0.5264, -16.2547);
  for (const auto& m : bench::TrackMethods(world, bench::OwnMethods(world, testing::ConfigDir()))) {
    // The robot integrates the true plant; the controller designs on the true or the fitted one.
    const auto a = bench::RunTrack(world, truth, m);
    const auto b = bench::RunTrack(world, truth, m, nullptr, &fitted);
    EXPECT_NEAR(b.error.mae, a.error.mae, 0.05 * a.error.mae) << m.label;
  }
}

}  // namespace
}  // namespace beatsync::sysid
