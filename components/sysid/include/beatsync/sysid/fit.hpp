// Identification of the voice-coil plant's J and B (paper 000 eq. 24, L, R, Kt known).
//
// Output error (ours): simulate the continuous model over the record from an estimated
// initial state with the recorded current (held over each sample, RK4), and minimise the
// position residual with Ceres (Levenberg-Marquardt; optional robust loss). Unbiased under
// position noise. Standard deviations from ceres::Covariance scaled by the residual variance.
//
// Equation error (the paper's least squares): with the state-variable filter
// F(s) = w^4 / (s + w)^4 on both sides, eq. 24 reads
//   Kt F u = J (L s^3 + R s^2) F theta + B (L s^2 + R s) F theta,
// linear in J and B; solved by linear least squares. Noise on theta enters the regressors,
// so the estimate is biased, the more the noisier the position.
#pragma once

#include <string>

#include "beatsync/robot/excitation.hpp"
#include "beatsync/robot/plant.hpp"
#include "beatsync/sysid/record.hpp"

namespace beatsync::sysid {

enum class Loss { kNone, kHuber, kCauchy };

struct FitOptions {
  bool free_J = true, free_B = true, free_L = false, free_R = false, free_Kt = false;
  Loss loss = Loss::kNone;
  double loss_scale_m = 1e-4;        // robust loss scale, m
  double holdout_fraction = 0.2;     // the last part of the record is held out for the fit quality
  double svf_bandwidth_hz = 30.0;    // equation error's state-variable filter
  int max_iterations = 50;
  bool verbose = false;              // Ceres's full report into the result
};

struct FitResult {
  robot::VoiceCoilParams params;     // the estimate (fixed ones as given)
  double J_sd = 0, B_sd = 0;
  double nrmse_pct = 0;              // on the held-out part: 100 |y - y^| / |y - mean y|
  double vaf_pct = 0;                // 100 (1 - var(y - y^) / var(y))
  double rms_residual_m = 0;
  int iterations = 0;
  double solve_time_s = 0;
  std::string report;                // Ceres's summary (FullReport with verbose, else BriefReport)
};

struct LeastSquaresResult {
  double J = 0, B = 0;
};

// Throws RecordError for bad records and InputError if the fit cannot identify the parameters.
FitResult FitOutputError(const Record& record, const robot::VoiceCoilParams& start, const FitOptions& options);
LeastSquaresResult FitEquationError(const Record& record, const robot::VoiceCoilParams& known, const FitOptions& options);

// Simulates the voice-coil model over a record's input from x0 = [q, v, theta]; returns theta.
std::vector<double> SimulatePosition(const Record& record, const robot::VoiceCoilParams& p, const double x0[3]);

// A simulated identification experiment: the excitation current on top of the stabilising
// position loop, the robot integrating the plant, position noise with sd = noise_pct % of
// the position's RMS. Ticks at rate_hz, each late by an exponential random time of mean
// tick_late_mean_s (0: exact ticks), the current reported as the robot node reports it.
Record SimulateExperiment(const robot::PlantConfig& plant, const robot::ExcitationConfig& excitation, double rate_hz,
                          double noise_pct, std::uint64_t seed, double tick_late_mean_s = 0.0);

}  // namespace beatsync::sysid
