#include "beatsync/sysid/fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

namespace beatsync::sysid {

namespace {

// RK4 substeps for each sample interval: the electrical pole R/L (3333 rad/s) must stay well
// inside RK4's stability region (h R / L < 0.7). Per interval, not from the mean period: a live
// record's ticks are irregular, and one 3.5 ms gap stepped like a 1 ms one is near RK4's
// stability limit (h R / L = 2.8) and wrecks the output-error fit.
std::vector<int> Substeps(const Record& r, const robot::VoiceCoilParams& p) {
  std::vector<int> n(r.size() > 0 ? r.size() - 1 : 0);
  for (std::size_t k = 0; k + 1 < r.size(); ++k)
    n[k] = std::max(1, static_cast<int>(std::ceil((r.t_s[k + 1] - r.t_s[k]) * p.R / p.L / 0.7)));
  return n;
}

// The model in physical states: L q' = u - R q; J v' = Kt q - B v; theta' = v.
template <typename T>
void Derivative(const T x[3], double u, const T& J, const T& B, const T& L, const T& R, const T& Kt, T dx[3]) {
  dx[0] = (T(u) - R * x[0]) / L;
  dx[1] = (Kt * x[0] - B * x[1]) / J;
  dx[2] = x[1];
}

template <typename T>
void Simulate(const Record& r, std::size_t end, const std::vector<int>& substeps, const T& J, const T& B, const T& L, const T& R,
              const T& Kt, const T* x0, T* theta_out) {
  T x[3] = {x0[0], x0[1], x0[2]};
  for (std::size_t k = 0; k < end; ++k) {
    theta_out[k] = x[2];
    if (k + 1 == end) break;
    const double h = (r.t_s[k + 1] - r.t_s[k]) / substeps[k];
    const double u = r.current_a[k];
    for (int s = 0; s < substeps[k]; ++s) {
      T k1[3], k2[3], k3[3], k4[3], tmp[3];
      Derivative(x, u, J, B, L, R, Kt, k1);
      for (int i = 0; i < 3; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
      Derivative(tmp, u, J, B, L, R, Kt, k2);
      for (int i = 0; i < 3; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
      Derivative(tmp, u, J, B, L, R, Kt, k3);
      for (int i = 0; i < 3; ++i) tmp[i] = x[i] + h * k3[i];
      Derivative(tmp, u, J, B, L, R, Kt, k4);
      for (int i = 0; i < 3; ++i) x[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
  }
}

// One residual per sample of the fitting part: simulated minus measured position.
struct OutputError {
  const Record* record;
  std::size_t n;
  std::vector<int> substeps;
  template <typename T>
  bool operator()(T const* const* p, T* residual) const {
    // Blocks: J, B, L, R, Kt, x0[3].
    Simulate(*record, n, substeps, p[0][0], p[1][0], p[2][0], p[3][0], p[4][0], p[5], residual);
    for (std::size_t k = 0; k < n; ++k) residual[k] -= T(record->position_m[k]);
    return true;
  }
};

}  // namespace

std::vector<double> SimulatePosition(const Record& record, const robot::VoiceCoilParams& p, const double x0[3]) {
  std::vector<double> theta(record.size());
  Simulate(record, record.size(), Substeps(record, p), p.J, p.B, p.L, p.R, p.Kt, x0, theta.data());
  return theta;
}

LeastSquaresResult FitEquationError(const Record& r, const robot::VoiceCoilParams& known, const FitOptions& options) {
  Validate(r);
  // 4th-order state-variable filter (s + w)^4 w_f = w^4 sig, integrated with the input held
  // (current) or linearly interpolated (position) between samples; its states are the
  // filtered signal and its first three derivatives.
  const double w = 2.0 * M_PI * options.svf_bandwidth_hz;
  const double c[4] = {std::pow(w, 4), 4 * std::pow(w, 3), 6 * w * w, 4 * w};
  auto filter = [&](const std::vector<double>& sig, bool hold) {
    std::vector<std::array<double, 4>> out(sig.size());
    std::array<double, 4> z{};
    const int sub = 8;
    auto deriv = [&](const std::array<double, 4>& s, double in) {
      return std::array<double, 4>{s[1], s[2], s[3], c[0] * (in - s[0]) - c[1] * s[1] - c[2] * s[2] - c[3] * s[3]};
    };
    for (std::size_t k = 0; k < sig.size(); ++k) {
      out[k] = z;
      if (k + 1 == sig.size()) break;
      const double h = (r.t_s[k + 1] - r.t_s[k]) / sub;
      for (int s = 0; s < sub; ++s) {
        auto in_at = [&](double f) { return hold ? sig[k] : sig[k] + (sig[k + 1] - sig[k]) * f; };
        const double f0 = static_cast<double>(s) / sub, f1 = (s + 0.5) / sub, f2 = (s + 1.0) / sub;
        auto add = [](std::array<double, 4> a, const std::array<double, 4>& b, double k) {
          for (int i = 0; i < 4; ++i) a[i] += k * b[i];
          return a;
        };
        const auto k1 = deriv(z, in_at(f0));
        const auto k2 = deriv(add(z, k1, 0.5 * h), in_at(f1));
        const auto k3 = deriv(add(z, k2, 0.5 * h), in_at(f1));
        const auto k4 = deriv(add(z, k3, h), in_at(f2));
        for (int i = 0; i < 4; ++i) z[i] += (h / 6.0) * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      }
    }
    return out;
  };
  const auto yf = filter(r.position_m, false);
  const auto uf = filter(r.current_a, true);
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  const double skip = 10.0 / w;  // the filter's transient
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (r.t_s[k] - r.t_s[0] < skip) continue;
    const Eigen::Vector2d phi(known.L * yf[k][3] + known.R * yf[k][2], known.L * yf[k][2] + known.R * yf[k][1]);
    A += phi * phi.transpose();
    b += phi * known.Kt * uf[k][0];
  }
  if (std::fabs(A.determinant()) < 1e-300) throw InputError(r.source + ": equation error: the regressors are singular");
  const Eigen::Vector2d x = A.ldlt().solve(b);
  return {x(0), x(1)};
}

FitResult FitOutputError(const Record& record, const robot::VoiceCoilParams& start, const FitOptions& options) {
  Validate(record);
  const auto t0 = std::chrono::steady_clock::now();
  FitResult result;
  double J = start.J, B = start.B, L = start.L, R = start.R, Kt = start.Kt;
  const std::size_t n_fit = std::max<std::size_t>(
      10, static_cast<std::size_t>(static_cast<double>(record.size()) * (1.0 - options.holdout_fraction)));
  // Initial state: at rest at the first position.
  double x0[3] = {0.0, 0.0, record.position_m[0]};
  std::vector<int> substeps = Substeps(record, start);

  auto* cost = new ceres::DynamicAutoDiffCostFunction<OutputError, 8>(new OutputError{&record, n_fit, std::move(substeps)});
  for (int i = 0; i < 5; ++i) cost->AddParameterBlock(1);
  cost->AddParameterBlock(3);
  cost->SetNumResiduals(static_cast<int>(n_fit));
  ceres::Problem problem;
  ceres::LossFunction* loss = nullptr;
  if (options.loss == Loss::kHuber) loss = new ceres::HuberLoss(options.loss_scale_m);
  if (options.loss == Loss::kCauchy) loss = new ceres::CauchyLoss(options.loss_scale_m);
  problem.AddResidualBlock(cost, loss, {&J, &B, &L, &R, &Kt, x0});
  const bool free[5] = {options.free_J, options.free_B, options.free_L, options.free_R, options.free_Kt};
  double* blocks[5] = {&J, &B, &L, &R, &Kt};
  for (int i = 0; i < 5; ++i)
    if (!free[i]) problem.SetParameterBlockConstant(blocks[i]);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  result.iterations = static_cast<int>(summary.iterations.size());
  result.report = options.verbose ? summary.FullReport() : summary.BriefReport();
  if (!summary.IsSolutionUsable()) throw InputError(record.source + ": the fit failed: " + summary.message);
  if ((J > 0) != (B > 0) || J == 0 || B == 0)
    throw InputError(record.source + ": the fit found J and B of different signs (J " + std::to_string(J) + ", B " +
                     std::to_string(B) + "): the record does not determine the mechanical pole");

  // Standard deviations: (J'J)^-1 scaled by the residual variance.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  co.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> pairs = {{&J, &J}, {&B, &B}};
  const double dof = std::max(1.0, static_cast<double>(n_fit) - 8.0);
  const double sigma2 = 2.0 * summary.final_cost / dof;
  if ((options.free_J || options.free_B) && !covariance.Compute(pairs, &problem))
    throw InputError(record.source + ": J and B are not identifiable from this record (singular information matrix): "
                     "excite the plant over a wider band");
  double cJ = 0, cB = 0;
  if (options.free_J) covariance.GetCovarianceBlock(&J, &J, &cJ);
  if (options.free_B) covariance.GetCovarianceBlock(&B, &B, &cB);
  result.J_sd = std::sqrt(std::max(cJ, 0.0) * sigma2);
  result.B_sd = std::sqrt(std::max(cB, 0.0) * sigma2);
  // An estimate whose standard deviation is a fifth of its value is not an identification.
  for (auto [name, value, sd] : {std::tuple{"J", J, result.J_sd}, std::tuple{"B", B, result.B_sd}})
    if (!std::isfinite(sd) || sd > 0.2 * std::fabs(value))
      throw InputError(record.source + ": " + name + " is not identifiable from this record (estimate " +
                       std::to_string(value) + ", sd " + std::to_string(sd) +
                       "): the excitation must cover the band around the mechanical pole B/J");

  result.params = start;
  result.params.J = J;
  result.params.B = B;
  result.params.L = L;
  result.params.R = R;
  result.params.Kt = Kt;
  result.rms_residual_m = std::sqrt(sigma2);
  // Fit quality on the held-out part, continuing the simulation past the fitting window.
  const auto sim = SimulatePosition(record, result.params, x0);
  const std::size_t begin = n_fit < record.size() ? n_fit : 0;
  double mean = 0;
  for (std::size_t k = begin; k < record.size(); ++k) mean += record.position_m[k];
  mean /= static_cast<double>(record.size() - begin);
  double se = 0, sy = 0, me = 0;
  for (std::size_t k = begin; k < record.size(); ++k) me += record.position_m[k] - sim[k];
  me /= static_cast<double>(record.size() - begin);
  double ve = 0;
  for (std::size_t k = begin; k < record.size(); ++k) {
    const double e = record.position_m[k] - sim[k];
    se += e * e;
    ve += (e - me) * (e - me);
    sy += (record.position_m[k] - mean) * (record.position_m[k] - mean);
  }
  result.nrmse_pct = sy > 0 ? 100.0 * std::sqrt(se / sy) : 0.0;
  result.vaf_pct = sy > 0 ? 100.0 * (1.0 - ve / sy) : 0.0;
  result.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!(result.nrmse_pct < 50.0))
    throw InputError(record.source + ": the fitted model does not explain the held-out record (NRMSE " +
                     std::to_string(result.nrmse_pct) + " %): no usable estimate (a start of the wrong sign convention?)");
  return result;
}

Record SimulateExperiment(const robot::PlantConfig& plant, const robot::ExcitationConfig& excitation, double rate_hz,
                          double noise_pct, std::uint64_t seed, double tick_late_mean_s) {
  robot::PlantConfig p = plant;
  p.position_noise_m = 0.0;  // noise is added below, relative to the motion
  robot::SimulatedRobot robot(p, seed);
  const robot::Excitation exc(excitation);
  const double dt = 1.0 / rate_hz;
  const double sign = robot::VelocityGain(plant) < 0 ? -1.0 : 1.0;
  // A real-time loop's ticks come late by a random amount (exponential; the robot node on this
  // project's VM: p50 ~60 us, p99 ~240 us); never past the next tick.
  std::mt19937_64 tick_rng(seed * 0x9E3779B97F4A7C15ULL + 5);
  std::exponential_distribution<double> lateness(tick_late_mean_s > 0 ? 1.0 / tick_late_mean_s : 1.0);
  Record r;
  r.source = "simulated experiment";
  const auto n = static_cast<std::size_t>(excitation.duration_s * rate_hz);
  double u = 0, t_prev = 0, integral_prev = 0;
  for (std::size_t k = 0; k <= n; ++k) {
    // As the robot node ticks: advance the plant to now with the input in force, measure,
    // compute the next input. The mean input over the period that just ended (what the robot
    // reports) is the previous sample's: applied over [t_k-1, t_k).
    const double late = tick_late_mean_s > 0 ? std::min(lateness(tick_rng), 0.9 * dt) : 0.0;
    const double t = static_cast<double>(k) * dt + late;
    if (k > 0) {
      robot.Step(u, t - t_prev);
      r.current_a.push_back((robot.applied_integral() - integral_prev) / (t - t_prev));
    }
    t_prev = t;
    integral_prev = robot.applied_integral();
    if (k == n) break;
    const double y = robot.position_m();
    u = exc.CommandAt(static_cast<double>(k) * dt, y, sign);
    r.t_s.push_back(t);
    r.position_m.push_back(y);
  }
  // Position noise relative to the motion's RMS.
  double mean = 0, sq = 0;
  for (double y : r.position_m) mean += y;
  mean /= static_cast<double>(n);
  for (double y : r.position_m) sq += (y - mean) * (y - mean);
  const double sd = 0.01 * noise_pct * std::sqrt(sq / static_cast<double>(n));
  std::mt19937_64 rng(seed * 0x2545F4914F6CDD1DULL + 11);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (double& y : r.position_m) y += sd * noise(rng);
  return r;
}

}  // namespace beatsync::sysid
