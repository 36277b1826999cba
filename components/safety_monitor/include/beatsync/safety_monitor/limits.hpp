// The limits the safety monitor checks on every sample it receives (no DDS, explicit time):
//   - the samples themselves, on every input: a NaN or infinite value, a stamp from the future
//     (beyond max_future_s), a stale one (acquired more than max_age_s ago), or one out of order
//     (its sequence number or stamp not after the last of its writer) is a fault of its topic;
//   - the tool against the tissue: the robot's measured position past the predicted POI now by
//     more than tissue_margin_m (tool - POI > margin; the tool stands off the tissue at a
//     negative offset) is a tool-tissue violation;
//   - the tracking error: |position - (POI + the surgeon's offset)| above max_tracking_error_m,
//     checked while tracking with prediction once tracking_error_after_s has passed;
//   - the command: |current| above max_current_a, or (where set) its change between two
//     commands of one writer faster than max_slew_a_per_s.
// Each fault is named with its topic, the value and the limit, at the time of the sample that
// broke it: the monitor changes the mode on that sample, inside one control period.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>

#include "beatsync/common/config.hpp"

namespace beatsync::safety {

enum class LimitFault {
  kNone,
  kNotFinite,          // a NaN or infinite value
  kFutureStamp,        // acquired after now (beyond the clock tolerance)
  kStaleSample,        // acquired too long ago
  kOutOfOrder,         // not after the last sample of its writer
  kToolTissue,         // the tool past the tissue surface plus the margin
  kTrackingError,      // the tool too far from where it should be
  kCommandMagnitude,   // |current| above the limit
  kCommandSlew,        // the current changing too fast
  kUnauthorisedWriter, // a command from a writer the system does not name (beatsync/common/writer_authority.hpp)
};
const char* ToString(LimitFault f);

struct LimitsConfig {
  double max_future_s = 0.005;          // a stamp this far after now is from the future, s
  double max_age_s = 0.5;               // a sample acquired longer ago is stale, s (the POI's ~0.2 s delay fits)
  // The tool may not pass the predicted POI by more, m. The margin covers the prediction's own
  // error: in a 10-minute live run with 0.5 mm the monitor saw the tool 1.06 mm past the
  // predicted POI while it was 0.45 mm short of the true one (an ESTOP on a 1.5 mm prediction error).
  double tissue_margin_m = 0.0015;
  double max_tracking_error_m = 0.01;   // |tool - (POI + offset)| above this, while tracking, m
  double tracking_error_after_s = 5.0;  // ... once tracking has lasted this long (the approach), s
  double max_current_a = 3.05;          // |command current| above this, A (the laws saturate at 3)
  // Command change between two commands of a writer, over their stamps' interval but at least
  // min_slew_interval_s (commands bunched after a host stall are one control step each), above
  // this, A/s. 0: off, the default: the laws here step rail to rail within a period (4.6 A in
  // 10 ms in a 10-minute live run), so no bound below the magnitude bound's own 610 A/s holds
  // them; set it for a law that should be smooth.
  double max_slew_a_per_s = 0.0;
  double min_slew_interval_s = 0.01;    // the control period
  static void Describe(config::Schema<LimitsConfig>& s);
};

struct LimitViolation {
  LimitFault fault = LimitFault::kNone;
  std::string topic;
  std::string reason;
  double t_s = 0;
};

class Limits {
 public:
  explicit Limits(const LimitsConfig& config = {}) : config_(config) {}

  // A sample of topic from writer at time now_s (the monitor's clock), acquired at stamp_s,
  // with sequence number seq, carrying `values` (all must be finite). Returns the fault, if any.
  std::optional<LimitViolation> OnSample(const std::string& topic, const std::string& writer, double now_s,
                                         double stamp_s, unsigned long long seq, std::initializer_list<double> values);

  // The loop's own values, after OnSample accepted their sample.
  // The predicted POI at a time (s, the monitor's clock), from motion/predicted; nullopt where
  // no prediction covers it.
  void SetPrediction(std::function<std::optional<double>(double)> poi_at) { poi_at_ = std::move(poi_at); }
  void SetSurgeonOffset(double offset_m) { offset_m_ = offset_m; }
  // Whether tracking with prediction is on, and since when (the tracking-error bound).
  void SetTracking(bool tracking, double now_s);
  // robot/state: the tool's measured position at stamp_s.
  std::optional<LimitViolation> OnToolPosition(double now_s, double stamp_s, double position_m);
  // robot/command from writer: its current at stamp_s.
  std::optional<LimitViolation> OnCommand(const std::string& writer, double now_s, double stamp_s, double current_a);

  const LimitsConfig& config() const { return config_; }

 private:
  LimitsConfig config_;
  struct Last {
    unsigned long long seq = 0;
    double stamp_s = -1e300;
  };
  std::map<std::string, Last> last_;  // per topic and writer
  struct LastCommand {
    double stamp_s;
    double current_a;
  };
  std::map<std::string, LastCommand> last_command_;  // per writer
  std::function<std::optional<double>(double)> poi_at_;
  std::optional<double> offset_m_;
  bool tracking_ = false;
  double tracking_since_ = 0;
};

}  // namespace beatsync::safety
