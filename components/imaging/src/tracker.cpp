#include "beatsync/imaging/tracker.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace beatsync::imaging {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

// Angle of a direction in [0, 180) degrees, image y down.
double AngleDeg(const cv::Point2d& d) {
  double a = std::atan2(d.y, d.x) / kDeg;
  while (a < 0) a += 180.0;
  while (a >= 180.0) a -= 180.0;
  return a;
}
double AngleDiff(double a, double b) {
  double d = std::fabs(a - b);
  while (d >= 180.0) d -= 180.0;
  return std::min(d, 180.0 - d);
}
cv::Point2d Normalize(const cv::Point2d& v) {
  const double n = std::hypot(v.x, v.y);
  return n > 0 ? v / n : cv::Point2d(1, 0);
}
}  // namespace

void TrackerConfig::Describe(config::Schema<TrackerConfig>& s) {
  s.Field("threshold", &TrackerConfig::threshold, "binary threshold, grey level",
          [](const int& v) { return (v >= 1 && v <= 254) ? std::string() : std::string("must be in [1, 254]"); });
  s.Field("tool_angle_deg", &TrackerConfig::tool_angle_deg, "expected tool direction, degrees below the horizontal",
          config::InRange(-89.0, 89.0));
  s.Field("arc_deg", &TrackerConfig::arc_deg, "arc around the expected directions searched", config::InRange(1.0, 90.0));
  s.Field("hough_min_length_px", &TrackerConfig::hough_min_length_px, "shortest Hough segment, px", config::InRange(5.0, 2000.0));
  s.Field("hough_max_gap_px", &TrackerConfig::hough_max_gap_px, "largest gap in a Hough segment, px", config::InRange(0.0, 200.0));
  s.Field("hough_votes", &TrackerConfig::hough_votes, "Hough accumulator threshold",
          [](const int& v) { return (v >= 1 && v <= 10000) ? std::string() : std::string("must be in [1, 10000]"); });
  s.Field("tool_roi_px", &TrackerConfig::tool_roi_px, "tool ROI half-width, px", config::InRange(2.0, 200.0));
  s.Field("tissue_roi_px", &TrackerConfig::tissue_roi_px, "tissue ROI half-depth, px", config::InRange(5.0, 500.0));
  s.Field("stride", &TrackerConfig::stride, "candidate rows and columns: every n-th",
          [](const int& v) { return (v >= 1 && v <= 10) ? std::string() : std::string("must be in [1, 10]"); });
  s.Field("robust_fit", &TrackerConfig::robust_fit, "Huber line fits (false: least squares)");
  s.Field("subpixel", &TrackerConfig::subpixel, "sub-pixel edges from the grey profile");
  s.Field("contact_px", &TrackerConfig::contact_px, "tip-to-edge distance that counts as contact, px", config::InRange(0.0, 50.0));
  s.Field("max_jump_mm", &TrackerConfig::max_jump_mm, "largest POI jump between frames, mm", config::InRange(0.1, 100.0));
  s.Field("min_frame_change", &TrackerConfig::min_frame_change,
          "a frame differing from the one before by less (mean absolute, grey levels) is a repeat: invalid (0: off)",
          config::InRange(0.0, 255.0));
  s.Field("min_neighbour_correlation", &TrackerConfig::min_neighbour_correlation,
          "a frame whose neighbouring pixels correlate less is not an image (random bytes): invalid (-1: off)",
          config::InRange(-1.0, 1.0));
  s.Group("registration", &TrackerConfig::registration, "image-to-robot registration");
}

double NeighbourCorrelation(const cv::Mat& grey, int row_stride) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, n = 0;
  for (int r = 0; r < grey.rows; r += std::max(1, row_stride)) {
    const std::uint8_t* p = grey.ptr<std::uint8_t>(r);
    for (int c = 0; c + 1 < grey.cols; ++c) {
      const double a = p[c], b = p[c + 1];
      sa += a;
      sb += b;
      saa += a * a;
      sbb += b * b;
      sab += a * b;
      n += 1;
    }
  }
  if (n < 2) return 0.0;
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  if (va <= 0 || vb <= 0) return 0.0;
  return (sab - sa * sb / n) / std::sqrt(va * vb);
}

PoiTracker::PoiTracker(const TrackerConfig& config) : config_(config) {}

cv::Vec4f PoiTracker::FitLine(std::vector<cv::Point2f> pts) const {
  cv::Vec4f l;
  cv::fitLine(pts, l, config_.robust_fit ? cv::DIST_HUBER : cv::DIST_L2, 0, 0.01, 0.01);
  if (!config_.robust_fit) return l;
  // Then drop what lies far off the line (the acoustic shadow, reverberations, speckle
  // spikes): beyond three times the median absolute distance, at least 2 px; refit.
  for (int iter = 0; iter < 2 && pts.size() > 8; ++iter) {
    std::vector<float> res;
    res.reserve(pts.size());
    for (const auto& p : pts) res.push_back(std::fabs((p.x - l[2]) * l[1] - (p.y - l[3]) * l[0]));
    std::vector<float> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const float cut = std::max(2.0f, 3.0f * sorted[sorted.size() / 2]);
    std::vector<cv::Point2f> kept;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (res[i] <= cut) kept.push_back(pts[i]);
    if (kept.size() == pts.size() || kept.size() < 8) break;
    pts.swap(kept);
    cv::fitLine(pts, l, cv::DIST_HUBER, 0, 0.01, 0.01);
  }
  return l;
}

double PoiTracker::Profile(const cv::Mat& gray, const cv::Point2d& at, const cv::Point2d& across) const {
  // Mean of bilinear samples across the line (+-1.5 px): a speckle-tolerant profile value.
  double sum = 0;
  int n = 0;
  for (double o = -1.5; o <= 1.5; o += 1.0) {
    const cv::Point2d q = at + across * o;
    const int x = static_cast<int>(std::floor(q.x)), y = static_cast<int>(std::floor(q.y));
    if (x < 0 || y < 0 || x + 1 >= gray.cols || y + 1 >= gray.rows) continue;
    const double fx = q.x - x, fy = q.y - y;
    const uchar* r0 = gray.ptr<uchar>(y);
    const uchar* r1 = gray.ptr<uchar>(y + 1);
    sum += (1 - fy) * ((1 - fx) * r0[x] + fx * r0[x + 1]) + fy * ((1 - fx) * r1[x] + fx * r1[x + 1]);
    ++n;
  }
  return n ? sum / n : -1.0;
}

std::optional<double> PoiTracker::Crossing(const cv::Mat& gray, const cv::Point2d& from, const cv::Point2d& d,
                                           double max_px, bool rising) const {
  const cv::Point2d across(-d.y, d.x);
  const double step = 1.0;  // coarse; the sub-pixel refinement below works at 0.25 px
  const double thr = config_.threshold;
  double prev = Profile(gray, from, across);
  if (prev < 0) return std::nullopt;
  for (double s = step; s <= max_px; s += step) {
    const double v = Profile(gray, from + d * s, across);
    if (v < 0) return std::nullopt;
    const bool crossed = rising ? (prev < thr && v >= thr) : (prev >= thr && v < thr);
    if (crossed) {
      // Confirm over the next 1.5 px (one speckle grain does not make an edge).
      bool steady = true;
      for (double k = 0.5; k <= 1.5; k += 0.5) {
        const double w = Profile(gray, from + d * (s + k), across);
        if (w < 0 || (rising ? w < thr : w >= thr)) steady = false;
      }
      if (!steady) {
        prev = v;
        continue;
      }
      if (!config_.subpixel) return s;
      // Sub-pixel: the crossing of the mid-level between the plateaus on either side.
      const double before = Profile(gray, from + d * std::max(0.0, s - 4.0), across);
      const double after = Profile(gray, from + d * (s + 4.0), across);
      const double mid = (before >= 0 && after >= 0) ? 0.5 * (before + after) : thr;
      const double fine = 0.25;
      double pa = before;
      for (double t = std::max(0.0, s - 4.0) + fine; t <= s + 4.0; t += fine) {
        const double pv = Profile(gray, from + d * t, across);
        if (pv < 0) break;
        if (rising ? (pa < mid && pv >= mid) : (pa >= mid && pv < mid)) return t - fine + fine * (mid - pa) / (pv - pa);
        pa = pv;
      }
      return s;
    }
    prev = v;
  }
  return std::nullopt;
}

bool PoiTracker::Acquire(const cv::Mat& binary, std::string* reason) {
  cv::Canny(binary, edges_, 50, 150);
  std::vector<cv::Vec4i> segs;
  cv::HoughLinesP(edges_, segs, 1.0, kDeg, config_.hough_votes, config_.hough_min_length_px, config_.hough_max_gap_px);
  const double half = 0.5 * config_.arc_deg;
  const double tool_angle = std::fmod(config_.tool_angle_deg + 180.0, 180.0);
  const double tissue_angle = std::fmod(tool_angle + 90.0, 180.0);
  const cv::Point2d axis = config_.registration.Direction();
  std::optional<cv::Vec4i> tool;
  double tool_len = 0;
  for (const auto& s : segs) {
    const cv::Point2d d(s[2] - s[0], s[3] - s[1]);
    const double len = std::hypot(d.x, d.y);
    if (AngleDiff(AngleDeg(d), tool_angle) <= half && len > tool_len) {
      tool = s;
      tool_len = len;
    }
  }
  if (!tool) {
    *reason = "tool not found (no line within the tool's arc)";
    return false;
  }
  cv::Point2d a((*tool)[0], (*tool)[1]), b((*tool)[2], (*tool)[3]);
  cv::Point2d d = Normalize(b - a);
  if (d.dot(axis) < 0) {
    d = -d;
    std::swap(a, b);
  }
  tool_ = {0.5 * (a + b), d};
  tip_ = b;  // the far end, refined by FitTool
  // The tissue: among lines perpendicular to the tool, the one that crosses the tool's line
  // nearest beyond its tip (the near edge).
  std::optional<Line> best;
  double best_s = 1e18;
  for (const auto& s : segs) {
    const cv::Point2d e(s[2] - s[0], s[3] - s[1]);
    if (AngleDiff(AngleDeg(e), tissue_angle) > half) continue;
    const cv::Point2d p(s[0], s[1]);
    const cv::Point2d n = Normalize(e);
    // Intersection of the tool line with this line, as a distance along the tool from the tip.
    const double den = d.x * n.y - d.y * n.x;
    if (std::fabs(den) < 1e-6) continue;
    const cv::Point2d w = p - tip_;
    const double along = (w.x * n.y - w.y * n.x) / den;
    if (along < -config_.contact_px - 4.0) continue;  // behind the tip: not the tissue ahead
    if (along < best_s) {
      best_s = along;
      best = Line{p, n};
    }
  }
  if (!best) {
    *reason = "tissue not found (no line perpendicular to the tool ahead of it)";
    return false;
  }
  tissue_ = *best;
  return true;
}

bool PoiTracker::FitTool(const cv::Mat& gray, std::string* reason) {
  const cv::Point2d n(-tool_.d.y, tool_.d.x);
  const double tip_s = (tip_ - tool_.p).dot(tool_.d);
  std::vector<cv::Point2f> pts;
  const int step = config_.stride;
  // The ROI's bounding box: the band around the shaft from the image edge to the tip.
  const cv::Point2d far_end = tool_.p - tool_.d * (gray.cols + gray.rows);
  const cv::Point2d near_end = tip_ + tool_.d * 4.0;
  const double m = config_.tool_roi_px;
  const int x0 = std::max(0, static_cast<int>(std::min(far_end.x, near_end.x) - m));
  const int x1 = std::min(gray.cols - 1, static_cast<int>(std::max(far_end.x, near_end.x) + m));
  const int y0 = std::max(0, static_cast<int>(std::min(far_end.y, near_end.y) - m));
  const int y1 = std::min(gray.rows - 1, static_cast<int>(std::max(far_end.y, near_end.y) + m));
  for (int y = y0 - y0 % step; y <= y1; y += step) {
    if (y < 0) continue;
    const uchar* row = gray.ptr<uchar>(y);
    for (int x = x0 - x0 % step; x <= x1; x += step) {
      if (row[x] < config_.threshold) continue;
      const cv::Point2d q(x, y);
      const cv::Point2d w = q - tool_.p;
      if (std::fabs(w.dot(n)) > config_.tool_roi_px) continue;
      if (w.dot(tool_.d) > tip_s + 4.0) continue;  // not into the tissue beyond the tip
      pts.emplace_back(static_cast<float>(x), static_cast<float>(y));
    }
  }
  if (pts.size() < 8) {
    *reason = "tool lost (" + std::to_string(pts.size()) + " shaft pixels in its ROI)";
    return false;
  }
  const cv::Vec4f l = FitLine(pts);
  cv::Point2d d(l[0], l[1]);
  if (d.dot(tool_.d) < 0) d = -d;
  if (AngleDiff(AngleDeg(d), AngleDeg(tool_.d)) > 10.0) {
    *reason = "tool direction jumped";
    return false;
  }
  tool_ = {cv::Point2d(l[2], l[3]), d};
  // The tip: the last bright-to-dark transition along the shaft line before the tissue (a
  // speckle dip inside the shaft is followed by bright again; the shaft's end by blood).
  const cv::Point2d en(-tissue_.d.y, tissue_.d.x);
  const double den = d.dot(en);
  if (std::fabs(den) < 1e-6) {
    *reason = "tool parallel to the tissue";
    return false;
  }
  // Search up to where the tissue edge was, plus what it can move in a frame (this frame's edge
  // is fitted after the tool).
  const double s_edge = (tissue_.p - tool_.p).dot(en) / den + config_.tissue_roi_px;
  const double s_tip = (tip_ - tool_.p).dot(d);
  const double s_start = std::max(s_tip - 40.0, (cv::Point2d(0, 0) - tool_.p).dot(d));
  const cv::Point2d across(-d.y, d.x);
  tip_ends_.clear();
  double s = s_start;
  while (s < s_edge - 1.0) {
    const auto fall = Crossing(gray, tool_.p + d * s, d, s_edge - s, false);
    if (!fall) break;
    const double at = s + *fall;
    // Dark for at least 3 px after it (or up to the edge): the shaft ended here.
    bool dark = true;
    for (double k = 1.0; k <= 3.0 && at + k < s_edge; k += 1.0)
      if (Profile(gray, tool_.p + d * (at + k), across) >= config_.threshold) dark = false;
    if (dark) tip_ends_.push_back(tool_.p + d * at);
    s = at + 1.0;
    // Past the first dark stretch, look for a brighter continuation of the shaft only.
    if (dark) {
      const auto rise = Crossing(gray, tool_.p + d * s, d, s_edge - s - 1.0, true);
      if (!rise) break;
      s += *rise;
    }
  }
  // Process() picks the last end before this frame's tissue edge (speckle in the tissue makes
  // dark stretches too); none: the tool touches the tissue.
  return true;
}

bool PoiTracker::InShadow(const cv::Point2d& q) const {
  // Under the shaft: between the shaft's entry and its tip in x (plus the shadow's blurred
  // border), deeper than the shaft.
  const double dx = tool_.d.x;
  if (std::fabs(dx) < 1e-6) return false;
  const double margin = 2.0 * config_.tool_roi_px;
  const bool under_x = dx > 0 ? q.x <= tip_.x + margin : q.x >= tip_.x - margin;
  if (!under_x) return false;
  const double shaft_y = tool_.p.y + (q.x - tool_.p.x) * tool_.d.y / dx;
  return q.y > shaft_y;
}

bool PoiTracker::FitTissue(const cv::Mat& gray, std::string* reason) {
  // Scan lines parallel to the tool, every `stride` px across it, from the tool side into the
  // tissue ROI: the first rising edge on each is a candidate of the near edge.
  const cv::Point2d d = tool_.d;
  const cv::Point2d n(-d.y, d.x);
  const cv::Point2d en(-tissue_.d.y, tissue_.d.x);
  const double den = d.dot(en);
  if (std::fabs(den) < 1e-6) {
    *reason = "tissue parallel to the tool";
    return false;
  }
  // Where the tool line meets the current edge estimate.
  const cv::Point2d hit = tool_.p + d * ((tissue_.p - tool_.p).dot(en) / den);
  std::vector<cv::Point2f> pts;
  const double reach = std::max(gray.cols, gray.rows);
  for (double off = -reach; off <= reach; off += config_.stride) {
    if (std::fabs(off) < config_.tool_roi_px + 6.0) continue;  // not through the shaft's own echo
    // The edge line at this offset across the tool, then back along the tool into the blood.
    const cv::Point2d on_edge = hit + tissue_.d * (off / std::max(std::fabs(tissue_.d.dot(n)), 0.2));
    const cv::Point2d from = on_edge - d * config_.tissue_roi_px;
    if (from.x < 2 || from.y < 2 || from.x >= gray.cols - 2 || from.y >= gray.rows - 2) continue;
    if (auto s = Crossing(gray, from, d, 2.0 * config_.tissue_roi_px, true)) {
      const cv::Point2d q = from + d * *s;
      // In the shaft's acoustic shadow (below it: the beam runs down the image) the first bright
      // pixel is the shadow's border, not the tissue edge.
      if (InShadow(q)) continue;
      pts.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
    }
  }
  if (pts.size() < 8) {
    *reason = "tissue lost (" + std::to_string(pts.size()) + " edge points in its ROI)";
    return false;
  }
  const cv::Vec4f l = FitLine(pts);
  cv::Point2d e(l[0], l[1]);
  if (e.dot(tissue_.d) < 0) e = -e;
  tissue_ = {cv::Point2d(l[2], l[3]), e};
  return true;
}

TrackResult PoiTracker::Process(const cv::Mat& frame) {
  TrackResult r;
  auto invalid = [&](std::string why) {
    r.valid = false;
    r.reason = std::move(why);
    // Lost: the next frame re-acquires from scratch, and its POI is not compared with the old one.
    tracking_ = false;
    last_poi_mm_.reset();
    return r;
  };
  if (frame.empty()) return invalid("empty frame");
  if (frame.type() != CV_8UC1) return invalid("wrong pixel type (8-bit grey expected)");
  if (size_.area() > 0 && frame.size() != size_)
    return invalid("wrong size " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) + " (tracking " +
                   std::to_string(size_.width) + "x" + std::to_string(size_.height) + ")");
  if (frame.cols < 32 || frame.rows < 32) return invalid("frame too small");
  if (config_.min_frame_change > 0) {
    // A repeat carries no new position: measuring it again at a new time would hold the POI still.
    const bool repeat = previous_.size() == frame.size() &&
                        cv::norm(frame, previous_, cv::NORM_L1) < config_.min_frame_change * static_cast<double>(frame.total());
    frame.copyTo(previous_);
    if (repeat) return invalid("frame frozen: the same image as the frame before");
  }
  const cv::Scalar mean = cv::mean(frame);
  if (mean[0] < 3.0) return invalid("frame is black");
  cv::threshold(frame, binary_, config_.threshold, 255, cv::THRESH_BINARY);
  const double bright = cv::countNonZero(binary_) / static_cast<double>(frame.total());
  if (bright > 0.6) return invalid("frame is saturated (" + std::to_string(static_cast<int>(100 * bright)) + " % over the threshold)");
  if (config_.min_neighbour_correlation > -1.0) {
    const double rho = NeighbourCorrelation(frame);
    if (rho < config_.min_neighbour_correlation) {
      char why[120];
      std::snprintf(why, sizeof why, "frame is not an image: neighbouring pixels correlate %.2f (below %.2f)", rho,
                    config_.min_neighbour_correlation);
      return invalid(why);
    }
  }
  if (size_.area() == 0) size_ = frame.size();
  std::string why;
  if (!tracking_) {
    if (!Acquire(binary_, &why)) return invalid(why);
    r.reacquired = true;
  }
  if (!FitTool(frame, &why) || !FitTissue(frame, &why)) return invalid(why);
  // The POI along the shaft line beyond the tip.
  const cv::Point2d d = tool_.d;
  const cv::Point2d en(-tissue_.d.y, tissue_.d.x);
  const double den = d.dot(en);
  const cv::Point2d cross = tool_.p + d * ((tissue_.p - tool_.p).dot(en) / den);
  // The shaft ends at its last dark transition before this frame's edge; none: it touches.
  std::optional<cv::Point2d> end;
  for (const cv::Point2d& e : tip_ends_)
    if ((e - cross).dot(d) < -1.0) end = e;
  tip_ = end ? *end : cross;
  const double gap = (cross - tip_).dot(d);
  cv::Point2d poi = cross;
  r.contact = gap <= config_.contact_px;
  if (!r.contact) {
    if (auto s = Crossing(frame, tip_, d, gap + config_.tissue_roi_px, true)) poi = tip_ + d * *s;
    // The first tissue pixel far from the fitted edge is speckle or clutter: trust the edge.
    if ((poi - cross).dot(d) < -3.0 || (poi - cross).dot(d) > 3.0) poi = cross;
  }
  r.shaft_point = tool_.p;
  r.shaft_dir = tool_.d;
  r.edge_point = tissue_.p;
  r.edge_dir = tissue_.d;
  const Registration& reg = config_.registration;
  r.tip_px = r.contact ? cross : tip_;
  r.poi_px = poi;
  r.tip_mm = reg.ToMm(r.tip_px);
  r.poi_mm = reg.ToMm(r.poi_px);
  r.distance_mm = r.poi_mm - r.tip_mm;
  if (last_poi_mm_ && std::fabs(r.poi_mm - *last_poi_mm_) > config_.max_jump_mm) {
    const double jump = std::fabs(r.poi_mm - *last_poi_mm_);
    return invalid("POI jumped " + std::to_string(jump) + " mm (probe moved?): re-acquiring");
  }
  last_poi_mm_ = r.poi_mm;
  tracking_ = true;
  r.valid = true;
  r.confidence = r.reacquired ? 0.6f : 0.95f;
  return r;
}

}  // namespace beatsync::imaging
