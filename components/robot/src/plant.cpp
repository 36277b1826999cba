#include "beatsync/robot/plant.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <filesystem>

namespace beatsync::robot {

using config::InRange;
using config::Positive;

void VoiceCoilParams::Describe(config::Schema<VoiceCoilParams>& s) {
  s.Field("L", &VoiceCoilParams::L, "coil inductance, H", Positive());
  s.Field("R", &VoiceCoilParams::R, "coil resistance, ohm", Positive());
  s.Field("Kt", &VoiceCoilParams::Kt, "back-EMF / force constant", Positive());
  s.Field("J", &VoiceCoilParams::J, "identified inertia term (sign convention: J, B same sign)",
          [](const double& v) { return (std::isfinite(v) && v != 0.0) ? std::string() : std::string("must be finite and non-zero"); });
  s.Field("B", &VoiceCoilParams::B, "identified damping term",
          [](const double& v) { return (std::isfinite(v) && v != 0.0) ? std::string() : std::string("must be finite and non-zero"); });
  s.Check("B", [](const VoiceCoilParams& p) {
    return (p.J > 0) == (p.B > 0) ? std::string()
                                  : std::string("J and B must have the same sign (else the mechanical pole -B/J is unstable)");
  });
}

void PhantomAxisParams::Describe(config::Schema<PhantomAxisParams>& s) {
  s.Field("mass_kg", &PhantomAxisParams::mass_kg, "apparent mass at the tip, kg", Positive());
  s.Field("damping_ns_m", &PhantomAxisParams::damping_ns_m, "viscous damping, N s/m", config::NonNegative());
  s.Field("coulomb_n", &PhantomAxisParams::coulomb_n, "Coulomb (back-drive) friction, N", config::NonNegative());
  s.Field("friction_smoothing_m_s", &PhantomAxisParams::friction_smoothing_m_s,
          "velocity scale of the smooth sign in the friction", Positive());
}

void PlantConfig::Describe(config::Schema<PlantConfig>& s) {
  s.Field("name", &PlantConfig::name, "plant name", config::NotEmpty());
  s.Enum("model", &PlantConfig::model, "plant model",
         {{"voice_coil", PlantModel::kVoiceCoil}, {"phantom_axis", PlantModel::kPhantomAxis}});
  s.Group("voice_coil", &PlantConfig::voice_coil, "voice-coil actuator (paper 000 eq. 24)");
  s.Group("phantom", &PlantConfig::phantom, "PHANToM-like axis (paper 002)");
  s.Field("input_limit", &PlantConfig::input_limit, "actuator saturation |u| <= this (A or N)", Positive());
  s.Field("input_delay_s", &PlantConfig::input_delay_s, "command-to-actuator transport delay, s", InRange(0.0, 1.0));
  s.Field("position_noise_m", &PlantConfig::position_noise_m, "position measurement noise sd, m", InRange(0.0, 0.01));
  s.Field("integration_step_s", &PlantConfig::integration_step_s, "RK4 step of the simulated robot, s",
          InRange(1e-6, 1e-2));
  s.Field("design_ts_s", &PlantConfig::design_ts_s, "sampling time of the design discretisation, s",
          InRange(1e-5, 1.0));
  s.Enum("design_method", &PlantConfig::design_method, "design discretisation",
         {{"tustin", Discretization::kTustin}, {"zoh", Discretization::kZoh}});
  s.Field("design_num", &PlantConfig::design_num, "discrete numerator in z^-1 (empty: computed)");
  s.Field("design_den", &PlantConfig::design_den, "discrete denominator in z^-1 (empty: computed)");
  s.Check("design_den", [](const PlantConfig& p) -> std::string {
    if (p.design_num.empty() != p.design_den.empty()) return "design_num and design_den go together";
    if (!p.design_den.empty() && std::fabs(p.design_den[0] - 1.0) > 1e-9) return "design_den[0] must be 1";
    return {};
  });
}

PlantConfig LoadPlant(const std::string& name_or_file, const std::string& config_dir) {
  std::string path = name_or_file;
  if (name_or_file.find('/') == std::string::npos &&
      (name_or_file.size() < 5 || name_or_file.substr(name_or_file.size() - 5) != ".yaml"))
    path = config_dir + "/plant/" + name_or_file + ".yaml";
  return config::LoadFile<PlantConfig>(path);
}

TransferFunction VoiceCoilTransferFunction(const VoiceCoilParams& p) {
  // (L s + R)(J s + B) s = L J s^3 + (L B + R J) s^2 + R B s
  return {{p.Kt}, {p.L * p.J, p.L * p.B + p.R * p.J, p.R * p.B, 0.0}};
}

StateSpace VoiceCoilStateSpace(const VoiceCoilParams& p) {
  const double a3 = p.L * p.J, a2 = p.L * p.B + p.R * p.J, a1 = p.R * p.B;
  StateSpace ss;
  ss.A = Eigen::MatrixXd::Zero(3, 3);
  ss.A(0, 1) = 1.0;
  ss.A(1, 2) = 1.0;
  ss.A(2, 1) = -a1 / a3;
  ss.A(2, 2) = -a2 / a3;
  ss.B = Eigen::MatrixXd::Zero(3, 1);
  ss.B(2, 0) = p.Kt / a3;
  ss.C = Eigen::MatrixXd::Zero(1, 3);
  ss.C(0, 0) = 1.0;
  return ss;
}

StateSpace PhantomAxisLinearStateSpace(const PhantomAxisParams& p) {
  StateSpace ss;
  ss.A = Eigen::MatrixXd::Zero(2, 2);
  ss.A(0, 1) = 1.0;
  ss.A(1, 1) = -p.damping_ns_m / p.mass_kg;
  ss.B = Eigen::MatrixXd::Zero(2, 1);
  ss.B(1, 0) = 1.0 / p.mass_kg;
  ss.C = Eigen::MatrixXd::Zero(1, 2);
  ss.C(0, 0) = 1.0;
  return ss;
}

StateSpace PlantStateSpace(const PlantConfig& plant) {
  return plant.model == PlantModel::kVoiceCoil ? VoiceCoilStateSpace(plant.voice_coil)
                                               : PhantomAxisLinearStateSpace(plant.phantom);
}

namespace {
// Polynomials, highest power first.
using Poly = std::vector<double>;
Poly Multiply(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}
Poly Power(const Poly& a, int n) {
  Poly r{1.0};
  for (int i = 0; i < n; ++i) r = Multiply(r, a);
  return r;
}
void AddScaled(Poly& acc, const Poly& p, double k) {
  // Right-aligned (same lowest power).
  if (p.size() > acc.size()) acc.insert(acc.begin(), p.size() - acc.size(), 0.0);
  const std::size_t off = acc.size() - p.size();
  for (std::size_t i = 0; i < p.size(); ++i) acc[off + i] += k * p[i];
}
// Characteristic polynomial det(zI - A) by Faddeev-LeVerrier, highest power first.
Poly CharPoly(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  Poly c(static_cast<std::size_t>(n) + 1, 0.0);
  c[0] = 1.0;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index k = 1; k <= n; ++k) {
    M = A * M + c[static_cast<std::size_t>(k - 1)] * Eigen::MatrixXd::Identity(n, n);
    c[static_cast<std::size_t>(k)] = -(A * M).trace() / static_cast<double>(k);
  }
  return c;
}
}  // namespace

DiscreteTransferFunction Tustin(const TransferFunction& tf, double ts) {
  const int n = static_cast<int>(std::max(tf.num.size(), tf.den.size())) - 1;
  const double k = 2.0 / ts;
  auto map = [&](const Poly& p) {
    Poly out(static_cast<std::size_t>(n) + 1, 0.0);
    const int deg = static_cast<int>(p.size()) - 1;
    for (int i = 0; i <= deg; ++i) {
      const int power = deg - i;  // coefficient p[i] multiplies s^power
      // s^power -> k^power (z - 1)^power (z + 1)^(n - power)
      const Poly term = Multiply(Power({1.0, -1.0}, power), Power({1.0, 1.0}, n - power));
      AddScaled(out, term, p[static_cast<std::size_t>(i)] * std::pow(k, power));
    }
    return out;
  };
  DiscreteTransferFunction d;
  d.ts = ts;
  d.num = map(tf.num);
  d.den = map(tf.den);
  // Dividing every coefficient by z^n turns powers of z into powers of z^-1, same order.
  const double lead = d.den[0];
  for (double& c : d.num) c /= lead;
  for (double& c : d.den) c /= lead;
  return d;
}

StateSpace ZohStateSpace(const StateSpace& ss, double ts) {
  const Eigen::Index n = ss.A.rows(), m = ss.B.cols();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = ss.A * ts;
  aug.topRightCorner(n, m) = ss.B * ts;
  const Eigen::MatrixXd e = aug.exp();
  StateSpace d;
  d.A = e.topLeftCorner(n, n);
  d.B = e.topRightCorner(n, m);
  d.C = ss.C;
  d.D = ss.D;
  return d;
}

StateSpace TustinStateSpace(const StateSpace& ss, double ts) {
  const Eigen::Index n = ss.A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd inv = (I - 0.5 * ts * ss.A).inverse();
  StateSpace d;
  d.A = inv * (I + 0.5 * ts * ss.A);
  d.B = inv * ss.B * ts;
  d.C = ss.C * inv;
  d.D = ss.D + (ss.C * inv * ss.B)(0, 0) * 0.5 * ts;
  return d;
}

DiscreteTransferFunction ToTransferFunction(const StateSpace& ss, double ts) {
  // G(z) = C (zI - A)^-1 B + D = [det(zI - A + B C) - det(zI - A)] / det(zI - A) + D.
  const Poly den = CharPoly(ss.A);
  const Poly with = CharPoly(ss.A - ss.B * ss.C);
  DiscreteTransferFunction d;
  d.ts = ts;
  d.den = den;
  d.num.assign(den.size(), 0.0);
  for (std::size_t i = 0; i < den.size(); ++i) d.num[i] = with[i] - den[i] + ss.D * den[i];
  return d;
}

DiscreteTransferFunction Discretize(const PlantConfig& plant, double ts, Discretization method) {
  if (method == Discretization::kTustin && plant.model == PlantModel::kVoiceCoil)
    return Tustin(VoiceCoilTransferFunction(plant.voice_coil), ts);
  const StateSpace c = PlantStateSpace(plant);
  const StateSpace d = method == Discretization::kZoh ? ZohStateSpace(c, ts) : TustinStateSpace(c, ts);
  return ToTransferFunction(d, ts);
}

double VelocityGain(const PlantConfig& plant) {
  if (plant.model == PlantModel::kVoiceCoil) return plant.voice_coil.Kt / (plant.voice_coil.R * plant.voice_coil.B);
  return 1.0 / std::max(plant.phantom.damping_ns_m, 1e-9);
}

SimulatedRobot::SimulatedRobot(const PlantConfig& plant, std::uint64_t seed, double initial_position_m)
    : plant_(plant), rng_(seed * 0x94D049BB133111EBULL + 5) {
  x_(0) = initial_position_m;
}

Eigen::Vector3d SimulatedRobot::Derivative(const Eigen::Vector3d& x, double u) const {
  Eigen::Vector3d dx = Eigen::Vector3d::Zero();
  if (plant_.model == PlantModel::kVoiceCoil) {
    const auto& p = plant_.voice_coil;
    const double a3 = p.L * p.J, a2 = p.L * p.B + p.R * p.J, a1 = p.R * p.B;
    dx(0) = x(1);
    dx(1) = x(2);
    dx(2) = (p.Kt * u - a2 * x(2) - a1 * x(1)) / a3;
  } else {
    const auto& p = plant_.phantom;
    const double friction = p.coulomb_n * std::tanh(x(1) / p.friction_smoothing_m_s);
    dx(0) = x(1);
    dx(1) = (u - p.damping_ns_m * x(1) - friction) / p.mass_kg;
  }
  return dx;
}

void SimulatedRobot::Step(double u, double dt) {
  const double cmd = std::clamp(u, -plant_.input_limit, plant_.input_limit);
  pending_.emplace_back(t_ + plant_.input_delay_s, cmd);  // a short queue: at most delay / dt + 1
  const int steps = std::max(1, static_cast<int>(std::ceil(dt / plant_.integration_step_s - 1e-9)));
  const double h = dt / steps;
  for (int i = 0; i < steps; ++i) {
    // The command in force now: the latest one whose delay has passed (zero-order hold).
    while (!pending_.empty() && pending_.front().first <= t_ + 1e-12) {
      applied_ = pending_.front().second;
      pending_.erase(pending_.begin());
    }
    const Eigen::Vector3d k1 = Derivative(x_, applied_);
    const Eigen::Vector3d k2 = Derivative(x_ + 0.5 * h * k1, applied_);
    const Eigen::Vector3d k3 = Derivative(x_ + 0.5 * h * k2, applied_);
    const Eigen::Vector3d k4 = Derivative(x_ + h * k3, applied_);
    x_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    applied_integral_ += applied_ * h;
    t_ += h;
  }
}

double SimulatedRobot::MeasuredPosition() {
  std::normal_distribution<double> n(0.0, 1.0);
  return x_(0) + plant_.position_noise_m * n(rng_);
}

}  // namespace beatsync::robot
