#include "beatsync/recorder/topics.hpp"
#include "beatsync/idl/topics.hpp"

namespace beatsync::recorder {

const char* ToString(idl::SafetyModeKind k) {
  switch (k) {
    case idl::MODE_TRACKING: return "TRACKING";
    case idl::MODE_FEEDBACK_ONLY: return "FEEDBACK_ONLY";
    case idl::MODE_RETRACT: return "RETRACT";
    case idl::MODE_ESTOP: return "ESTOP";
  }
  return "?";
}

const char* ToString(idl::CardiacStateKind k) {
  switch (k) {
    case idl::CARDIAC_UNKNOWN: return "UNKNOWN";
    case idl::CARDIAC_A_ISOVOLUMIC_CONTRACTION: return "A_ISOVOLUMIC_CONTRACTION";
    case idl::CARDIAC_B_EJECTION: return "B_EJECTION";
    case idl::CARDIAC_C_ISOVOLUMIC_RELAXATION: return "C_ISOVOLUMIC_RELAXATION";
    case idl::CARDIAC_D_VENTRICULAR_FILLING: return "D_VENTRICULAR_FILLING";
    case idl::CARDIAC_E_ATRIAL_SYSTOLE: return "E_ATRIAL_SYSTOLE";
    case idl::CARDIAC_F_IRREGULARITY: return "F_IRREGULARITY";
  }
  return "?";
}

const char* ToString(idl::EcgWaveKind k) {
  switch (k) {
    case idl::WAVE_P: return "P";
    case idl::WAVE_QRS: return "QRS";
    case idl::WAVE_T: return "T";
  }
  return "?";
}

const char* ToString(idl::NodeStatusKind k) {
  switch (k) {
    case idl::NODE_STARTING: return "STARTING";
    case idl::NODE_OK: return "OK";
    case idl::NODE_DEGRADED: return "DEGRADED";
    case idl::NODE_FAILED: return "FAILED";
    case idl::NODE_STOPPING: return "STOPPING";
  }
  return "?";
}

std::string TableName(const std::string& topic) {
  std::string t = topic;
  for (char& c : t)
    if (c == '/' || c == '.' || c == '-') c = '_';
  return t;
}

TopicBinding<idl::UsFramePubSubType> UsFrameTopic() {
  using S = idl::UsFrame;
  TopicBinding<idl::UsFramePubSubType> b{topics::kUsFrame.name, {}, {}};
  b.fields.Int("width", [](const S& s) { return s.width(); })
      .Int("height", [](const S& s) { return s.height(); })
      .Int("step", [](const S& s) { return s.step(); })
      .Real("mm_per_px_x", [](const S& s) { return s.mm_per_px_x(); })
      .Real("mm_per_px_y", [](const S& s) { return s.mm_per_px_y(); })
      .Int("pixel_bytes", [](const S& s) { return static_cast<std::int64_t>(s.pixels().size()); });
  return b;
}

TopicBinding<idl::PoiMeasurementPubSubType> UsPoiTopic() {
  using S = idl::PoiMeasurement;
  TopicBinding<idl::PoiMeasurementPubSubType> b{topics::kUsPoi.name, {}, {}};
  b.fields.Int("frame_seq", [](const S& s) { return static_cast<std::int64_t>(s.frame_seq()); })
      .Int("valid", [](const S& s) { return s.valid(); })
      .Real("confidence", [](const S& s) { return s.confidence(); })
      .Text("reason", [](const S& s) { return s.reason(); })
      .Int("contact", [](const S& s) { return s.contact(); })
      .Real("poi_position_m", [](const S& s) { return s.poi_position_m(); })
      .Real("tool_poi_distance_m", [](const S& s) { return s.tool_poi_distance_m(); })
      .Real("tool_tip_position_m", [](const S& s) { return s.tool_tip_position_m(); })
      .Real("poi_px_x", [](const S& s) { return s.poi_px_x(); })
      .Real("poi_px_y", [](const S& s) { return s.poi_px_y(); })
      .Real("tip_px_x", [](const S& s) { return s.tip_px_x(); })
      .Real("tip_px_y", [](const S& s) { return s.tip_px_y(); });
  return b;
}

TopicBinding<idl::EcgSamplesPubSubType> EcgSamplesTopic() {
  using S = idl::EcgSamples;
  TopicBinding<idl::EcgSamplesPubSubType> b{topics::kEcgSamples.name, {}, {}};
  b.fields.Real("sample_rate_hz", [](const S& s) { return s.sample_rate_hz(); })
      .Int("first_sample_index", [](const S& s) { return static_cast<std::int64_t>(s.first_sample_index()); })
      .Int("lead", [](const S& s) { return s.lead(); })
      .Int("n_samples", [](const S& s) { return static_cast<std::int64_t>(s.samples_mv().size()); })
      .Numbers<float>("samples_mv", [](const S& s) -> const std::vector<float>& { return s.samples_mv(); })
      .Int("second_lead", [](const S& s) { return s.second_lead(); })
      .Numbers<float>("second_lead_mv", [](const S& s) -> const std::vector<float>& { return s.second_lead_mv(); });
  return b;
}

TopicBinding<idl::EcgWavePubSubType> EcgWaveTopic() {
  using S = idl::EcgWave;
  TopicBinding<idl::EcgWavePubSubType> b{topics::kEcgWave.name, {}, {}};
  b.fields.Text("kind", [](const S& s) { return ToString(s.kind()); })
      .Int("wave_time_ns", [](const S& s) { return s.wave_time_ns(); })
      .Int("detected_ns", [](const S& s) { return s.detected_ns(); })
      .Real("rr_s", [](const S& s) { return s.rr_s(); })
      .Real("amplitude", [](const S& s) { return s.amplitude(); })
      .Int("revises_previous", [](const S& s) { return s.revises_previous() ? 1 : 0; });
  b.retime_fields = [](S& s, const auto& map) {
    s.wave_time_ns(map(s.wave_time_ns()));
    s.detected_ns(map(s.detected_ns()));
  };
  return b;
}

TopicBinding<idl::HeartStatePubSubType> HeartStateTopic() {
  using S = idl::HeartState;
  TopicBinding<idl::HeartStatePubSubType> b{topics::kHeartState.name, {}, {}};
  b.fields.Text("state", [](const S& s) { return ToString(s.state()); })
      .Int("state_entered_ns", [](const S& s) { return s.state_entered_ns(); })
      .Real("rr_s", [](const S& s) { return s.rr_s(); })
      .Real("heart_rate_bpm", [](const S& s) { return s.heart_rate_bpm(); })
      .Text("reason", [](const S& s) { return s.reason(); });
  b.retime_fields = [](S& s, const auto& map) { s.state_entered_ns(map(s.state_entered_ns())); };
  return b;
}

TopicBinding<idl::PredictedMotionPubSubType> MotionPredictedTopic() {
  using S = idl::PredictedMotion;
  TopicBinding<idl::PredictedMotionPubSubType> b{topics::kMotionPredicted.name, {}, {}};
  b.fields.Int("poi_seq", [](const S& s) { return static_cast<std::int64_t>(s.poi_seq()); })
      .Int("t0_ns", [](const S& s) { return s.t0_ns(); })
      .Real("dt_s", [](const S& s) { return s.dt_s(); })
      .Real("poi_now_m", [](const S& s) { return s.poi_m().empty() ? 0.0 : s.poi_m().front(); })
      .Numbers<double>("poi_m", [](const S& s) -> const std::vector<double>& { return s.poi_m(); })
      .Text("method", [](const S& s) { return s.method(); })
      .Int("valid", [](const S& s) { return s.valid(); });
  b.retime_fields = [](S& s, const auto& map) { s.t0_ns(map(s.t0_ns())); };
  return b;
}

TopicBinding<idl::SurgeonCommandPubSubType> SurgeonCommandTopic() {
  using S = idl::SurgeonCommand;
  TopicBinding<idl::SurgeonCommandPubSubType> b{topics::kSurgeonCommand.name, {}, {}};
  b.fields.Real("offset_m", [](const S& s) { return s.offset_m(); })
      .Real("offset_velocity_m_s", [](const S& s) { return s.offset_velocity_m_s(); })
      .Int("engaged", [](const S& s) { return s.engaged(); });
  return b;
}

TopicBinding<idl::HapticFeedbackPubSubType> HapticFeedbackTopic() {
  using S = idl::HapticFeedback;
  TopicBinding<idl::HapticFeedbackPubSubType> b{topics::kHapticFeedback.name, {}, {}};
  b.fields.Real("force_n", [](const S& s) { return s.force_n(); })
      .Real("tool_poi_distance_m", [](const S& s) { return s.tool_poi_distance_m(); })
      .Text("mode", [](const S& s) { return ToString(s.mode()); });
  return b;
}

TopicBinding<idl::RobotStatePubSubType> RobotStateTopic() {
  using S = idl::RobotState;
  TopicBinding<idl::RobotStatePubSubType> b{topics::kRobotState.name, {}, {}};
  b.fields.Int("command_seq", [](const S& s) { return static_cast<std::int64_t>(s.command_seq()); })
      .Real("position_m", [](const S& s) { return s.position_m(); })
      .Real("velocity_m_s", [](const S& s) { return s.velocity_m_s(); })
      .Real("current_a", [](const S& s) { return s.current_a(); })
      .Real("command_current_a", [](const S& s) { return s.command_current_a(); })
      .Int("command_received_ns", [](const S& s) { return s.command_received_ns(); })
      .Int("retracting", [](const S& s) { return s.retracting(); })
      .Text("command_source", [](const S& s) { return s.command_source(); });
  b.retime_fields = [](S& s, const auto& map) {
    if (s.command_received_ns() != 0) s.command_received_ns(map(s.command_received_ns()));
  };
  return b;
}

TopicBinding<idl::RobotCommandPubSubType> RobotCommandTopic() {
  using S = idl::RobotCommand;
  TopicBinding<idl::RobotCommandPubSubType> b{topics::kRobotCommand.name, {}, {}};
  b.fields.Int("motion_seq", [](const S& s) { return static_cast<std::int64_t>(s.motion_seq()); })
      .Int("state_seq", [](const S& s) { return static_cast<std::int64_t>(s.state_seq()); })
      .Real("current_a", [](const S& s) { return s.current_a(); })
      .Real("reference_m", [](const S& s) { return s.reference_m(); })
      .Text("law", [](const S& s) { return s.law(); })
      .Real("approach_standoff_m", [](const S& s) { return s.approach_standoff_m(); });
  return b;
}

TopicBinding<idl::SafetyModePubSubType> SafetyModeTopic() {
  using S = idl::SafetyMode;
  TopicBinding<idl::SafetyModePubSubType> b{topics::kSafetyMode.name, {}, {}};
  b.fields.Text("mode", [](const S& s) { return ToString(s.mode()); })
      .Text("reason", [](const S& s) { return s.reason(); })
      .Text("trigger", [](const S& s) { return s.trigger(); });
  return b;
}

TopicBinding<idl::SecurityEventPubSubType> SecurityEventTopic() {
  using S = idl::SecurityEvent;
  TopicBinding<idl::SecurityEventPubSubType> b{topics::kSecurityEvent.name, {}, {}};
  b.fields.Text("kind", [](const S& s) { return s.kind(); })
      .Text("topic", [](const S& s) { return s.topic(); })
      .Text("detail", [](const S& s) { return s.detail(); });
  return b;
}

TopicBinding<idl::SimTruthPubSubType> SimTruthTopic() {
  using S = idl::SimTruth;
  TopicBinding<idl::SimTruthPubSubType> b{topics::kSimTruth.name, {}, {}};
  b.fields.Real("poi_m", [](const S& s) { return s.poi_m(); })
      .Real("heartbeat_m", [](const S& s) { return s.heartbeat_m(); })
      .Real("breathing_m", [](const S& s) { return s.breathing_m(); })
      .Real("beat_phase", [](const S& s) { return s.beat_phase(); })
      .Real("rr_s", [](const S& s) { return s.rr_s(); })
      .Int("last_r_wave_ns", [](const S& s) { return s.last_r_wave_ns(); })
      .Text("cardiac_state", [](const S& s) { return ToString(s.cardiac_state()); })
      .Int("arrhythmia", [](const S& s) { return s.arrhythmia(); });
  b.retime_fields = [](S& s, const auto& map) { s.last_r_wave_ns(map(s.last_r_wave_ns())); };
  return b;
}

std::string FormatClockOffsets(const std::vector<idl::HostClockOffset>& offsets) {
  std::string out;
  for (const auto& o : offsets) {
    if (!out.empty()) out += ';';
    out += o.host() + ' ' + std::to_string(o.offset_ns()) + ' ' + std::to_string(o.delay_ns()) + ' ' + std::to_string(o.exchanges());
  }
  return out;
}

TopicBinding<idl::HealthPubSubType> HealthTopic() {
  using S = idl::Health;
  TopicBinding<idl::HealthPubSubType> b{topics::kHealth.name, {}, {}};
  b.fields.Text("node", [](const S& s) { return s.node(); })
      .Text("status", [](const S& s) { return ToString(s.status()); })
      .Real("cpu_percent", [](const S& s) { return s.cpu_percent(); })
      .Int("rss_kb", [](const S& s) { return static_cast<std::int64_t>(s.rss_kb()); })
      .Text("host", [](const S& s) { return s.host(); })
      .Text("clock_offsets", [](const S& s) { return FormatClockOffsets(s.clock_offsets()); })
      .Text("detail", [](const S& s) { return s.detail(); });
  return b;
}

TopicBinding<idl::ClockRequestPubSubType> ClockRequestTopic() {
  using S = idl::ClockRequest;
  TopicBinding<idl::ClockRequestPubSubType> b{topics::kClockRequest.name, {}, {}};
  b.fields.Text("responder", [](const S& s) { return s.responder(); })
      .Text("requester_host", [](const S& s) { return s.requester_host(); })
      .Int("t1_ns", [](const S& s) { return s.t1_ns(); });
  b.retime_fields = [](S& s, const auto& map) { s.t1_ns(map(s.t1_ns())); };
  return b;
}

TopicBinding<idl::ClockReplyPubSubType> ClockReplyTopic() {
  using S = idl::ClockReply;
  TopicBinding<idl::ClockReplyPubSubType> b{topics::kClockReply.name, {}, {}};
  b.fields.Text("requester", [](const S& s) { return s.requester(); })
      .Text("responder_host", [](const S& s) { return s.responder_host(); })
      .Int("t1_ns", [](const S& s) { return s.t1_ns(); })
      .Int("t2_ns", [](const S& s) { return s.t2_ns(); })
      .Int("t3_ns", [](const S& s) { return s.t3_ns(); });
  b.retime_fields = [](S& s, const auto& map) {
    s.t1_ns(map(s.t1_ns()));
    s.t2_ns(map(s.t2_ns()));
    s.t3_ns(map(s.t3_ns()));
  };
  return b;
}

TopicBinding<idl::PingPubSubType> PingTopic() {
  using S = idl::Ping;
  TopicBinding<idl::PingPubSubType> b{topics::kPing.name, {}, {}};
  b.fields.Int("payload_bytes", [](const S& s) { return static_cast<std::int64_t>(s.payload().size()); });
  return b;
}

std::vector<std::string> AllTopics() {
  std::vector<std::string> out;
  ForEachTopic([&](const auto& b) { out.push_back(b.topic); });
  return out;
}

}  // namespace beatsync::recorder
