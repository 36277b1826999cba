// What the safety monitor decides from the streams it watches (no DDS, explicit time): the
// system may track only while every watched stream has started, is alive and in deadline, and
// says its samples are valid.
// Before all have started the mode is RETRACT "waiting for ..."; a fault after tracking began
// retracts with the stream and the fault as the reason. Latched, it stays there until the
// monitor is restarted; otherwise tracking resumes once every stream has been clean again for
// StreamWatchOptions::recovery_s (a transient stall of the host retracts, then re-engages).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace beatsync::safety {

enum class Mode { kTracking, kFeedbackOnly, kRetract, kEstop };
const char* ToString(Mode m);

enum class StreamFault { kNone, kDeadlineMissed, kLivelinessLost, kUnmatched, kInvalid };

struct Decision {
  Mode mode = Mode::kRetract;
  std::string reason;   // human-readable
  std::string trigger;  // the stream that caused it ("" when none)
};

struct StreamWatchOptions {
  bool latch = false;       // a fault keeps RETRACT until restart
  double recovery_s = 1.0;  // unlatched: every stream clean this long before tracking resumes, s
  // A missed deadline is a fault only once the stream has been silent this long since its last
  // sample (0: at once). A shorter gap, one the controllers ride through on the prediction
  // horizon and the surgeon's last offset they hold, is reported in the TRACKING reason and
  // counted (ridden_through()), not retracted on.
  double ride_through_s = 0.0;
  // A writer lost (liveliness, unmatched) while the topic had a sample this recently: another
  // writer carries it (the standby, once the owner died; Fast DDS 2.9 may count the standby not
  // alive then), so the samples, not the count, decide: the deadline and the line above (s).
  double alive_evidence_s = 0.02;
};

class StreamWatch {
 public:
  StreamWatch(std::vector<std::string> topics, StreamWatchOptions options);
  // Per topic, another line than ride_through_s: the controllers cover a gap in
  // motion/predicted from the horizon they hold, one in surgeon/command from its last offset.
  void SetRideThrough(const std::string& topic, double gap_s) { ride_through_by_topic_[topic] = gap_s; }
  double RideThrough(const std::string& topic) const {
    auto it = ride_through_by_topic_.find(topic);
    return it != ride_through_by_topic_.end() ? it->second : options_.ride_through_s;
  }
  // Time passes (s): a recovery may complete.
  void Tick(double t_s);
  // A sample arrived on topic at time t (s). One that says it is not valid (a prediction made
  // without measurements) does not start its stream, and after the start is a fault until a
  // valid one comes.
  void OnSample(const std::string& topic, double t_s, bool valid = true);
  // A QoS fault on topic at time t.
  void OnFault(const std::string& topic, StreamFault fault, double t_s);
  // The mode now.
  const Decision& decision() const { return decision_; }
  // Whether tracking was ever allowed.
  bool tracked() const { return tracked_; }
  // Gaps ridden through (a deadline missed, then a sample within ride_through_s of the last).
  int ridden_through() const { return ridden_through_; }
  const std::vector<std::string>& topics() const { return topics_; }

 private:
  struct Stream {
    bool started = false;
    StreamFault fault = StreamFault::kNone;
    double fault_t = 0;
    StreamFault last_fault = StreamFault::kNone;  // the fault it recovered from
    double last_fault_t = 0;
    double clean_since = -1e300;  // first sample after the last fault, s
    double last_sample_t = -1e300;  // the last valid sample, s
    bool gap_open = false;          // a deadline missed, not yet a fault (ride_through_s)
  };
  void Decide(double t_s);

  std::vector<std::string> topics_;
  StreamWatchOptions options_;
  std::map<std::string, Stream> streams_;
  Decision decision_;
  bool tracked_ = false;
  std::optional<Decision> latched_;
  int ridden_through_ = 0;
  std::map<std::string, double> ride_through_by_topic_;
  std::string last_ride_;  // the last gap ridden through, for the TRACKING reason
};

}  // namespace beatsync::safety
