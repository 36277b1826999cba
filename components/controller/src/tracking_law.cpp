#include "beatsync/controller/tracking_law.hpp"

#include <algorithm>
#include <cmath>

namespace beatsync::control {

const char* ToString(LawKind law) {
  switch (law) {
    case LawKind::kProportional: return "P";
    case LawKind::kSmithOne: return "SP I";
    case LawKind::kSmithTwo: return "SP II";
    case LawKind::kGpc: return "GPC";
    case LawKind::kRhmpc: return "LQ-MPC";
  }
  return "?";
}

void TrackingLawConfig::Describe(config::Schema<TrackingLawConfig>& s) {
  s.Enum("law", &TrackingLawConfig::law, "control law",
         {{"proportional", LawKind::kProportional},
          {"smith_one", LawKind::kSmithOne},
          {"smith_two", LawKind::kSmithTwo},
          {"gpc", LawKind::kGpc},
          {"rhmpc", LawKind::kRhmpc}});
  s.Field("gain_a_per_mm", &TrackingLawConfig::gain_a_per_mm, "proportional / Smith gain |C|, A per mm",
          config::Positive());
  s.Field("smith_delay_steps", &TrackingLawConfig::smith_delay_steps, "Smith predictors: delay of D^-, periods",
          config::IntInRange(0, 10000));
  s.Group("gpc", &TrackingLawConfig::gpc, "GPC (paper 000)");
  s.Group("rhmpc", &TrackingLawConfig::rhmpc, "receding-horizon LQ (paper 002)");
  s.Field("observer_process_noise", &TrackingLawConfig::observer_process_noise,
          "LQ-MPC observer process noise variance", config::Positive());
}

int ReferenceSteps(const TrackingLawConfig& c) {
  switch (c.law) {
    case LawKind::kProportional:
    case LawKind::kSmithOne:
    case LawKind::kSmithTwo: return 0;
    case LawKind::kGpc: return c.gpc.d + c.gpc.nu;  // w up to N2 = d + N_u (paper 000 eq. 9)
    case LawKind::kRhmpc: return c.rhmpc.horizon;   // y_est over k0 .. k0 + T (paper 002 eq. 8)
  }
  return 0;
}

namespace {
ProportionalConfig ProportionalFor(const TrackingLawConfig& c, const robot::PlantConfig& plant,
                                   const robot::PlantConfig& design) {
  ProportionalConfig p;
  p.gain_a_per_mm = c.gain_a_per_mm;
  p.plant_sign = robot::VelocityGain(design) < 0 ? -1.0 : 1.0;
  p.input_limit = plant.input_limit;
  return p;
}
}  // namespace

TrackingLaw::TrackingLaw(const TrackingLawConfig& config, const robot::PlantConfig& plant,
                         const robot::PlantConfig& design, double dt, double initial_position_m)
    : config_(config), dt_(dt), input_limit_(plant.input_limit), proportional_(ProportionalFor(config, plant, design)) {
  switch (config.law) {
    case LawKind::kProportional:
      break;
    case LawKind::kSmithOne:
    case LawKind::kSmithTwo:
      smith_.emplace(config.law == LawKind::kSmithOne ? SmithVariant::kOne : SmithVariant::kTwo,
                     config.smith_delay_steps, ProportionalFor(config, plant, design));
      break;
    case LawKind::kGpc: {
      // The plant file's own discretisation when it has one at this period (sysid writes it).
      robot::DiscreteTransferFunction tf;
      if (!design.design_num.empty() && std::fabs(design.design_ts_s - dt) < 1e-12) {
        tf.num = design.design_num;
        tf.den = design.design_den;
      } else {
        tf = robot::Discretize(design, dt, design.design_method);
      }
      GpcConfig g = config.gpc;
      g.input_limit = plant.input_limit;
      gpc_.emplace(tf.den, tf.num, g);
      break;
    }
    case LawKind::kRhmpc: {
      const auto d = robot::ZohStateSpace(robot::PlantStateSpace(design), dt);
      Eigen::MatrixXd phi = d.A, gamma = d.B, h = d.C;
      AugmentInputDelay(&phi, &gamma, &h, static_cast<int>(std::lround(design.input_delay_s / dt)));
      RhmpcConfig r = config.rhmpc;
      r.input_limit = plant.input_limit;
      mpc_.emplace(phi, gamma, h, r);
      observer_.emplace(phi, gamma, h, config.observer_process_noise,
                        std::max(plant.position_noise_m * plant.position_noise_m, 1e-14));
      Eigen::VectorXd x0 = Eigen::VectorXd::Zero(phi.rows());
      x0(0) = initial_position_m;
      observer_->Reset(x0);
      break;
    }
  }
  reference_steps_ = ReferenceSteps(config);
  reference_.resize(static_cast<std::size_t>(reference_steps_) + 1);
}

double TrackingLaw::Update(const LawInputs& in) {
  auto reference = [&](int j) { return in.surgeon_offset_m + in.poi_m(static_cast<double>(j) * dt_); };
  double u = 0;
  switch (config_.law) {
    case LawKind::kProportional:
      u = proportional_.Update(reference(0) - in.measured_position_m);
      break;
    case LawKind::kSmithOne:
    case LawKind::kSmithTwo:
      u = smith_->Update(in.surgeon_offset_m, in.delayed_distance_m.value_or(in.surgeon_offset_m),
                         in.measured_position_m, in.poi_m(0.0));
      break;
    case LawKind::kGpc: {
      // w(t + j), j = N1 .. N2 = d + 1 .. d + N_u (paper 000 eq. 9).
      std::vector<double> w(static_cast<std::size_t>(config_.gpc.nu));
      for (int i = 0; i < config_.gpc.nu; ++i) w[static_cast<std::size_t>(i)] = reference(config_.gpc.d + 1 + i);
      u = gpc_->Update(in.measured_position_m, w);
      break;
    }
    case LawKind::kRhmpc: {
      // x^(k|k-n) from the input the robot held over the last n periods, then the correction.
      if (observer_predict_pending_)
        for (int i = 0; i < std::max(1, in.periods); ++i) observer_->Predict(in.applied_last_input.value_or(last_u_));
      const Eigen::VectorXd& x = observer_->Correct(in.measured_position_m);
      for (std::size_t j = 0; j < reference_.size(); ++j) reference_[j] = reference(static_cast<int>(j));
      u = mpc_->Update(x, reference_);
      observer_predict_pending_ = true;
      break;
    }
  }
  u = std::clamp(u, -input_limit_, input_limit_);
  last_u_ = u;
  return u;
}

}  // namespace beatsync::control
