#include "beatsync/imaging/registration.hpp"

#include <cmath>
#include <numbers>

namespace beatsync::imaging {

void Registration::Describe(config::Schema<Registration>& s) {
  s.Field("origin_x_px", &Registration::origin_x_px, "image x of robot position 0, px", config::InRange(-1e4, 1e4));
  s.Field("origin_y_px", &Registration::origin_y_px, "image y of robot position 0, px", config::InRange(-1e4, 1e4));
  s.Field("axis_angle_deg", &Registration::axis_angle_deg, "tool axis below the horizontal, degrees",
          config::InRange(-89.0, 89.0));
  s.Field("mm_per_px", &Registration::mm_per_px, "pixel size, mm", config::InRange(1e-3, 10.0));
}

cv::Point2d Registration::Direction() const {
  const double a = axis_angle_deg * std::numbers::pi / 180.0;
  return {std::cos(a), std::sin(a)};
}

cv::Point2d Registration::ToPixel(double s_mm) const {
  return cv::Point2d(origin_x_px, origin_y_px) + Direction() * (s_mm / mm_per_px);
}

double Registration::ToMm(const cv::Point2d& px) const {
  return (px - cv::Point2d(origin_x_px, origin_y_px)).dot(Direction()) * mm_per_px;
}

void ScannerCalibration::Describe(config::Schema<ScannerCalibration>& s) {
  s.Group("registration", &ScannerCalibration::registration, "image-to-robot registration");
  s.Field("axis_offset_mm", &ScannerCalibration::axis_offset_mm, "robot frame = registered axis position - this, mm",
          config::InRange(-1e4, 1e4));
}

}  // namespace beatsync::imaging
