// Synthetic B-mode ultrasound frames of the tool and the heart tissue (paper 000 sec. IV-A):
// an 8-bit image, 4.5 cm deep; the tool shaft a bright linear reflector entering at an angle,
// with an acoustic shadow and reverberation (comet tail) below it, its tip at the robot
// position mapped through the image-to-robot registration; the tissue a bright band whose near
// edge passes through the POI, perpendicular to the tool axis (1-DOF motion along the axis);
// multiplicative Rayleigh speckle, a point-spread-function blur, depth attenuation and a random
// gain drift. Truth: tool tip and POI in pixels and mm, and whether they touch.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <random>
#include <vector>

#include "beatsync/common/config.hpp"
#include "beatsync/imaging/registration.hpp"

namespace beatsync::sim {

using imaging::Registration;  // the imaging core's geometry (beatsync/imaging/registration.hpp)

struct UltrasoundConfig {
  int width = 640;
  int height = 480;
  Registration registration;
  double poi_mean_mm = 30.0;       // robot-frame position of the POI's mean (the image's middle)
  double tool_diameter_mm = 1.2;
  double tissue_thickness_mm = 10.0;
  double tissue_echo = 170.0;      // mean grey level of tissue
  double tool_echo = 250.0;
  double blood_echo = 18.0;
  double shadow = 0.35;            // intensity factor in the tool's acoustic shadow
  double reverberation = 0.35;     // first comet-tail echo, relative to the shaft
  double speckle = 0.8;            // Rayleigh speckle strength (0: none, 1: fully developed)
  double psf_axial_px = 1.0;       // PSF sd, pixels
  double psf_lateral_px = 2.0;
  double attenuation_db_per_cm = 1.5;
  double gain_drift = 0.02;        // per-frame random walk of the overall gain (sd)
  double noise = 3.0;              // additive electronic noise, grey levels
  static void Describe(config::Schema<UltrasoundConfig>& s);
};

struct Scenario;
// The simulated scanner's calibration: its registration, and the axis offset that puts the
// POI's mean at the scenario's poi_offset_mm in the robot frame.
imaging::ScannerCalibration ScannerCalibrationOf(const Scenario& scenario);

struct FrameTruth {
  cv::Point2d tip_px, poi_px;
  double tip_mm = 0, poi_mm = 0;   // robot frame
  bool contact = false;
};

class UltrasoundImager {
 public:
  UltrasoundImager(const UltrasoundConfig& config, std::uint64_t seed);
  // Renders the frame for a tool tip and a POI at robot-frame positions (mm). If the tip is
  // past the tissue edge, the tissue is indented: the edge follows the tip (contact).
  cv::Mat Render(double tip_mm, double poi_mm, FrameTruth* truth);
  const UltrasoundConfig& config() const { return config_; }

 private:
  UltrasoundConfig config_;
  std::mt19937_64 rng_;
  double gain_ = 1.0;
  static constexpr int kSpecklePool = 6;
  std::vector<cv::Mat> speckle_pool_;  // Rayleigh fields twice the frame's size
  cv::Mat echo_, depth_gain_, noise_;
};

}  // namespace beatsync::sim
