// The POI tracker of paper 000 sec. IV-A on B-mode frames (OpenCV only, no DDS):
//   1. binary threshold;
//   2. acquisition (first frame, or after tracking was lost): Hough (cv::HoughLinesP on the
//      edges of the binary image) for the longest line within a pi/4 arc of the expected tool
//      direction - the tool - and the longest within a pi/4 arc perpendicular to it - the
//      tissue; regions of interest around both;
//   3. tracking: cv::fitLine on candidate pixels from every third row and column of each ROI -
//      the tool's centre line, and the tissue's near edge (the first bright pixel from the tool
//      side on each scan line);
//   4. the tool tip: where the shaft ends along its line; the POI: the first tissue pixel beyond
//      the tip along the shaft line, or, when tool and tissue touch, the intersection of the
//      shaft line with the tissue edge;
//   5. the ROIs follow each frame; a failed frame returns invalid with its reason and the next
//      frame re-acquires with Hough.
// Robust variants (ours, on by default, each measured in docs/results.md): Huber fitLine, and
// sub-pixel edges from the grey profile.
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>
#include <string>

#include "beatsync/common/config.hpp"
#include "beatsync/imaging/registration.hpp"

namespace beatsync::imaging {

struct TrackerConfig {
  int threshold = 100;                  // binary threshold, grey level
  double tool_angle_deg = 25.0;         // expected tool direction (below the horizontal) ...
  double arc_deg = 45.0;                // ... within this arc (pi/4)
  double hough_min_length_px = 60.0;
  double hough_max_gap_px = 8.0;
  int hough_votes = 40;
  double tool_roi_px = 10.0;            // tool ROI: this far from the shaft line
  double tissue_roi_px = 70.0;          // tissue ROI: this far from the edge line (inter-frame motion)
  int stride = 3;                       // every third row and column
  bool robust_fit = true;               // cv::DIST_HUBER (else DIST_L2, the paper's least squares)
  bool subpixel = true;                 // edges from the grey profile (else the first pixel over the threshold)
  double contact_px = 3.0;              // tip within this of the tissue edge: contact
  double max_jump_mm = 4.0;             // a larger POI jump between frames: tracking lost
  // A frame whose mean absolute difference from the one before is below this (grey levels) is
  // a repeat, not a new image: a frozen scanner or a grabber faster than the scanner. Live
  // B-mode always changes (speckle and electronic noise: 4.9-14.9 between consecutive frames of
  // a 30 s live run here). 0: off.
  double min_frame_change = 0.05;
  // A frame whose horizontally neighbouring pixels correlate less than this is not a B-mode
  // image (the probe's point-spread function blurs every echo over several pixels): a corrupted
  // frame of random bytes, on which line fits would find a tool and a tissue anyway. -1: off.
  double min_neighbour_correlation = 0.3;
  Registration registration;       // image-to-robot registration
  static void Describe(config::Schema<TrackerConfig>& s);
};

struct TrackResult {
  bool valid = false;
  float confidence = 0;
  std::string reason;        // why invalid
  bool contact = false;
  bool reacquired = false;   // Hough ran for this frame
  cv::Point2d tip_px, poi_px;
  double tip_mm = 0, poi_mm = 0;   // robot frame (registration)
  double distance_mm = 0;          // POI - tip along the tool axis (frame independent)
  // The fitted lines (a point and a unit direction), for overlays.
  cv::Point2d shaft_point, shaft_dir, edge_point, edge_dir;
};

// The correlation of horizontally neighbouring pixels over every `row_stride`-th row.
double NeighbourCorrelation(const cv::Mat& grey, int row_stride = 4);

class PoiTracker {
 public:
  explicit PoiTracker(const TrackerConfig& config);
  TrackResult Process(const cv::Mat& frame);
  bool tracking() const { return tracking_; }
  void Reset() { tracking_ = false; }

 private:
  struct Line {
    cv::Point2d p, d;  // a point and a unit direction
  };
  bool Acquire(const cv::Mat& binary, std::string* reason);
  bool FitTool(const cv::Mat& gray, std::string* reason);
  bool FitTissue(const cv::Mat& gray, std::string* reason);
  bool InShadow(const cv::Point2d& q) const;
  double Profile(const cv::Mat& gray, const cv::Point2d& at, const cv::Point2d& across) const;
  cv::Vec4f FitLine(std::vector<cv::Point2f> pts) const;
  // Along the line from `from` in direction d, the first crossing of the threshold in the
  // given sense (rising: dark to bright); distance in px, or nullopt within max_px.
  std::optional<double> Crossing(const cv::Mat& gray, const cv::Point2d& from, const cv::Point2d& d, double max_px,
                                 bool rising) const;

  TrackerConfig config_;
  bool tracking_ = false;
  cv::Size size_;
  Line tool_, tissue_;
  cv::Point2d tip_;
  std::vector<cv::Point2d> tip_ends_;  // this frame's bright-to-dark transitions along the shaft line
  std::optional<double> last_poi_mm_;
  cv::Mat binary_, edges_;
  cv::Mat previous_;  // the frame before (the repeat check)
};

}  // namespace beatsync::imaging
