// Image-to-robot registration for 1-DOF motion along the tool axis: the robot-frame position s
// (mm) of a point on the axis is its distance from `origin` along `axis_angle_deg`. A site
// calibrates its scanner to this; the simulated scanner draws through the same geometry.
#pragma once

#include <opencv2/core.hpp>

#include "beatsync/common/config.hpp"

namespace beatsync::imaging {

struct Registration {
  double origin_x_px = 40.0;       // image point of s = 0
  double origin_y_px = 120.0;
  double axis_angle_deg = 25.0;    // tool axis, degrees below the horizontal (image y grows downwards)
  double mm_per_px = 0.09375;      // 4.5 cm over 480 rows, square pixels
  static void Describe(config::Schema<Registration>& s);
  cv::Point2d ToPixel(double s_mm) const;
  double ToMm(const cv::Point2d& px) const;  // projection on the axis
  cv::Point2d Direction() const;             // unit vector along the axis (towards the tissue)
};

// A scanner's calibration as the imaging node applies it: the registration, and where the
// registered axis's origin lies in the robot frame (robot position = axis position - offset).
// A site measures it once per setup; beatsync-live writes the simulated scanner's.
struct ScannerCalibration {
  Registration registration;
  double axis_offset_mm = 0.0;     // robot frame = registered axis position - this, mm
  static void Describe(config::Schema<ScannerCalibration>& s);
};

}  // namespace beatsync::imaging
