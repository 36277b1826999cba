#include "beatsync/simulator/ultrasound.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <numbers>

namespace beatsync::sim {

void UltrasoundConfig::Describe(config::Schema<UltrasoundConfig>& s) {
  s.Field("width", &UltrasoundConfig::width, "image width, px",
          [](const int& v) { return (v >= 64 && v <= 4096) ? std::string() : std::string("must be in [64, 4096]"); });
  s.Field("height", &UltrasoundConfig::height, "image height, px",
          [](const int& v) { return (v >= 64 && v <= 4096) ? std::string() : std::string("must be in [64, 4096]"); });
  s.Group("registration", &UltrasoundConfig::registration, "image-to-robot registration");
  s.Field("poi_mean_mm", &UltrasoundConfig::poi_mean_mm, "robot-frame position of the POI's mean, mm",
          config::InRange(-1e3, 1e3));
  s.Field("tool_diameter_mm", &UltrasoundConfig::tool_diameter_mm, "tool shaft diameter, mm", config::InRange(0.1, 10.0));
  s.Field("tissue_thickness_mm", &UltrasoundConfig::tissue_thickness_mm, "tissue band thickness, mm",
          config::InRange(0.5, 100.0));
  s.Field("tissue_echo", &UltrasoundConfig::tissue_echo, "tissue grey level", config::InRange(0.0, 255.0));
  s.Field("tool_echo", &UltrasoundConfig::tool_echo, "tool grey level", config::InRange(0.0, 255.0));
  s.Field("blood_echo", &UltrasoundConfig::blood_echo, "blood grey level", config::InRange(0.0, 255.0));
  s.Field("shadow", &UltrasoundConfig::shadow, "intensity factor in the acoustic shadow", config::InRange(0.0, 1.0));
  s.Field("reverberation", &UltrasoundConfig::reverberation, "comet-tail echo relative to the shaft",
          config::InRange(0.0, 1.0));
  s.Field("speckle", &UltrasoundConfig::speckle, "speckle strength (0..1)", config::InRange(0.0, 2.0));
  s.Field("psf_axial_px", &UltrasoundConfig::psf_axial_px, "PSF sd, axial, px", config::InRange(0.0, 20.0));
  s.Field("psf_lateral_px", &UltrasoundConfig::psf_lateral_px, "PSF sd, lateral, px", config::InRange(0.0, 20.0));
  s.Field("attenuation_db_per_cm", &UltrasoundConfig::attenuation_db_per_cm, "depth attenuation, dB/cm",
          config::InRange(0.0, 20.0));
  s.Field("gain_drift", &UltrasoundConfig::gain_drift, "per-frame gain random walk sd", config::InRange(0.0, 0.5));
  s.Field("noise", &UltrasoundConfig::noise, "electronic noise sd, grey levels", config::InRange(0.0, 100.0));
}

UltrasoundImager::UltrasoundImager(const UltrasoundConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed * 0xBF58476D1CE4E5B9ULL + 13) {
  depth_gain_.create(config.height, config.width, CV_32F);
  const double mm_per_px = config.registration.mm_per_px;
  for (int y = 0; y < config.height; ++y) {
    // Round-trip attenuation, partly compensated by the scanner's time-gain control.
    const double db = 0.5 * config.attenuation_db_per_cm * (y * mm_per_px / 10.0);
    depth_gain_.row(y).setTo(std::pow(10.0, -db / 20.0));
  }
}

cv::Mat UltrasoundImager::Render(double tip_mm, double poi_mm, FrameTruth* truth) {
  const UltrasoundConfig& c = config_;
  const Registration& reg = c.registration;
  const cv::Point2d dir = reg.Direction();
  const cv::Point2d normal(-dir.y, dir.x);  // perpendicular to the axis
  const bool contact = tip_mm >= poi_mm;
  // The tissue edge: at the POI, or pushed to the tip when the tool presses into it.
  const double edge_mm = std::max(poi_mm, tip_mm);
  const cv::Point2d tip = reg.ToPixel(tip_mm);
  const cv::Point2d edge = reg.ToPixel(edge_mm);

  // Echo map: blood, the tissue band beyond the edge (perpendicular to the axis), the shaft.
  echo_.create(c.height, c.width, CV_32F);
  echo_.setTo(c.blood_echo);
  const double thick_px = c.tissue_thickness_mm / reg.mm_per_px;
  const double far = 4.0 * (c.width + c.height);
  const cv::Point2d e0 = edge - normal * far, e1 = edge + normal * far;
  std::vector<cv::Point> band = {e0, e1, e1 + dir * thick_px, e0 + dir * thick_px};
  cv::fillConvexPoly(echo_, band, cv::Scalar(c.tissue_echo), cv::LINE_AA);
  // Acoustic shadow: everything deeper than the shaft, in the columns the shaft covers.
  const cv::Point2d entry = tip - dir * far;
  const double r_px = 0.5 * c.tool_diameter_mm / reg.mm_per_px;
  {
    cv::Mat shadow_mask = cv::Mat::zeros(c.height, c.width, CV_8U);
    std::vector<cv::Point> poly = {entry, tip, tip + cv::Point2d(0, c.height * 2.0), entry + cv::Point2d(0, c.height * 2.0)};
    cv::fillConvexPoly(shadow_mask, poly, cv::Scalar(255), cv::LINE_AA);
    cv::Mat factor;
    shadow_mask.convertTo(factor, CV_32F, -(1.0 - c.shadow) / 255.0, 1.0);
    cv::multiply(echo_, factor, echo_);
  }
  // Reverberation: fading copies of the shaft below it.
  for (int k = 1; k <= 3; ++k) {
    const cv::Point2d off(0, k * 3.0 * r_px + k * 6.0);
    cv::line(echo_, entry + off, tip + off, cv::Scalar(c.tool_echo * c.reverberation * std::pow(0.55, k - 1)),
             std::max(1, static_cast<int>(r_px)), cv::LINE_AA);
  }
  // The shaft's round end reaches the tip exactly.
  cv::line(echo_, entry, tip - dir * r_px, cv::Scalar(c.tool_echo), std::max(1, static_cast<int>(std::lround(2 * r_px))),
           cv::LINE_AA);
  echo_ = echo_.mul(depth_gain_);

  // Multiplicative speckle: the modulus of a complex Gaussian field (Rayleigh), mixed with 1 by
  // the speckle strength. Fields are drawn once into a pool; each frame takes one at a random
  // offset (speckle decorrelates from frame to frame as the tissue moves).
  cv::RNG cvrng(rng_());
  if (speckle_pool_.empty()) {
    for (int i = 0; i < kSpecklePool; ++i) {
      cv::Mat a(2 * c.height, 2 * c.width, CV_32F), b(2 * c.height, 2 * c.width, CV_32F), mag;
      cvrng.fill(a, cv::RNG::NORMAL, 0.0, 1.0);
      cvrng.fill(b, cv::RNG::NORMAL, 0.0, 1.0);
      cv::magnitude(a, b, mag);
      mag *= c.speckle / 1.2533141373155;  // mean of Rayleigh(1) = sqrt(pi/2)
      mag += 1.0 - c.speckle;
      speckle_pool_.push_back(mag);
    }
  }
  const cv::Mat& field = speckle_pool_[static_cast<std::size_t>(cvrng.uniform(0, kSpecklePool))];
  const cv::Rect window(cvrng.uniform(0, c.width), cvrng.uniform(0, c.height), c.width, c.height);
  cv::Mat img = echo_.mul(field(window));
  // PSF: anisotropic Gaussian (longer laterally).
  if (c.psf_axial_px > 0 || c.psf_lateral_px > 0)
    cv::GaussianBlur(img, img, cv::Size(0, 0), std::max(c.psf_lateral_px, 0.01), std::max(c.psf_axial_px, 0.01));
  std::normal_distribution<double> n(0.0, 1.0);
  gain_ = std::clamp(gain_ * (1.0 + c.gain_drift * n(rng_)), 0.7, 1.3);
  noise_.create(c.height, c.width, CV_32F);
  cvrng.fill(noise_, cv::RNG::NORMAL, 0.0, c.noise);
  img = img * gain_ + noise_;
  cv::Mat out;
  img.convertTo(out, CV_8U);
  if (truth) {
    truth->tip_px = tip;
    truth->poi_px = edge;
    truth->tip_mm = tip_mm;
    truth->poi_mm = edge_mm;
    truth->contact = contact;
  }
  return out;
}

}  // namespace beatsync::sim
