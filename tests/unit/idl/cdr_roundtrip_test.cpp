// Every IDL type survives CDR serialisation unchanged (fields set to non-default values, so a
// member the serialiser dropped or reordered shows).
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "beatsync/idl/DiagnosticsPubSubTypes.h"
#include "beatsync/idl/EcgPubSubTypes.h"
#include "beatsync/idl/ImagingPubSubTypes.h"
#include "beatsync/idl/MotionPubSubTypes.h"
#include "beatsync/idl/RobotPubSubTypes.h"
#include "beatsync/idl/SafetyPubSubTypes.h"
#include "beatsync/idl/SimPubSubTypes.h"
#include "beatsync/idl/TeleopPubSubTypes.h"

namespace beatsync::idl {
namespace {

void FillHeader(SampleHeader& h, int salt) {
  h.stamp_acquired_ns(1'700'000'000'123'456'789LL + salt);
  h.stamp_published_ns(1'700'000'000'223'456'789LL + salt);
  h.seq(0xFFFFFFFF00ULL + static_cast<unsigned>(salt));
  h.source_id("node." + std::to_string(salt));
}

template <typename PubSubT>
void ExpectRoundTrip(typename PubSubT::type& sample) {
  PubSubT type;
  const uint32_t size = type.getSerializedSizeProvider(&sample)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  ASSERT_TRUE(type.serialize(&sample, &payload)) << type.getName();
  typename PubSubT::type back;
  ASSERT_TRUE(type.deserialize(&payload, &back)) << type.getName();
  EXPECT_TRUE(back == sample) << type.getName() << " changed in a CDR round trip";
  // A default-constructed sample differs, so the comparison is not vacuous.
  EXPECT_FALSE(typename PubSubT::type() == sample) << type.getName();
}

TEST(CdrRoundTrip, UsFrame) {
  UsFrame s;
  FillHeader(s.header(), 1);
  s.width(4);
  s.height(3);
  s.step(4);
  s.mm_per_px_x(0.07);
  s.mm_per_px_y(0.09375);
  s.pixels({0, 1, 2, 3, 250, 251, 252, 253, 9, 8, 7, 6});
  ExpectRoundTrip<UsFramePubSubType>(s);
}

TEST(CdrRoundTrip, PoiMeasurement) {
  PoiMeasurement s;
  FillHeader(s.header(), 2);
  s.frame_seq(77);
  s.valid(true);
  s.confidence(0.75f);
  s.reason("tool not found");
  s.contact(true);
  s.poi_position_m(0.0123);
  s.tool_poi_distance_m(-0.004);
  s.tool_tip_position_m(0.0083);
  s.poi_px_x(320.5);
  s.poi_px_y(240.25);
  s.tip_px_x(300.0);
  s.tip_px_y(200.0);
  ExpectRoundTrip<PoiMeasurementPubSubType>(s);
}

TEST(CdrRoundTrip, EcgSamples) {
  EcgSamples s;
  FillHeader(s.header(), 3);
  s.sample_rate_hz(360.0);
  s.first_sample_index(650000);
  s.lead(1);
  s.samples_mv({-0.145f, 0.2f, 1.25f});
  ExpectRoundTrip<EcgSamplesPubSubType>(s);
  s.second_lead(0);
  s.second_lead_mv({0.5f, -0.25f, 0.125f});
  ExpectRoundTrip<EcgSamplesPubSubType>(s);
}

TEST(CdrRoundTrip, EcgWave) {
  EcgWave s;
  FillHeader(s.header(), 4);
  s.kind(WAVE_T);
  s.wave_time_ns(5);
  s.detected_ns(6);
  s.rr_s(0.8);
  s.amplitude(12.5);
  ExpectRoundTrip<EcgWavePubSubType>(s);
  s.revises_previous(true);
  ExpectRoundTrip<EcgWavePubSubType>(s);
}

TEST(CdrRoundTrip, HeartState) {
  HeartState s;
  FillHeader(s.header(), 5);
  s.state(CARDIAC_F_IRREGULARITY);
  s.state_entered_ns(123);
  s.rr_s(0.52);
  s.heart_rate_bpm(115.0);
  s.reason("QRS before T");
  ExpectRoundTrip<HeartStatePubSubType>(s);
}

TEST(CdrRoundTrip, PredictedMotion) {
  PredictedMotion s;
  FillHeader(s.header(), 6);
  s.poi_seq(9);
  s.t0_ns(1'700'000'000'000'000'000LL);
  s.dt_s(0.01);
  s.poi_m({0.001, 0.002, 0.0035});
  s.method("hermite+ekf");
  s.valid(true);
  ExpectRoundTrip<PredictedMotionPubSubType>(s);
}

TEST(CdrRoundTrip, SurgeonCommandAndHapticFeedback) {
  SurgeonCommand c;
  FillHeader(c.header(), 7);
  c.offset_m(-0.005);
  c.offset_velocity_m_s(0.001);
  c.engaged(true);
  ExpectRoundTrip<SurgeonCommandPubSubType>(c);
  HapticFeedback f;
  FillHeader(f.header(), 8);
  f.force_n(0.3);
  f.tool_poi_distance_m(0.004);
  f.mode(MODE_RETRACT);
  ExpectRoundTrip<HapticFeedbackPubSubType>(f);
}

TEST(CdrRoundTrip, RobotStateAndCommand) {
  RobotState s;
  FillHeader(s.header(), 9);
  s.command_seq(10);
  s.position_m(0.011);
  s.velocity_m_s(-0.02);
  s.current_a(0.4);
  s.retracting(true);
  s.command_source("controller.backup");
  ExpectRoundTrip<RobotStatePubSubType>(s);
  RobotCommand c;
  FillHeader(c.header(), 10);
  c.motion_seq(11);
  c.state_seq(12);
  c.current_a(-0.7);
  c.reference_m(0.009);
  c.law("gpc");
  c.approach_standoff_m(0.004);
  ExpectRoundTrip<RobotCommandPubSubType>(c);
}

TEST(CdrRoundTrip, SafetyMode) {
  SafetyMode s;
  FillHeader(s.header(), 11);
  s.mode(MODE_FEEDBACK_ONLY);
  s.reason("arrhythmia: QRS early");
  s.trigger("heart/state");
  ExpectRoundTrip<SafetyModePubSubType>(s);
}

TEST(CdrRoundTrip, SimTruth) {
  SimTruth s;
  FillHeader(s.header(), 12);
  s.poi_m(0.004);
  s.heartbeat_m(0.003);
  s.breathing_m(0.001);
  s.beat_phase(0.42);
  s.rr_s(0.93);
  s.last_r_wave_ns(55);
  s.cardiac_state(CARDIAC_B_EJECTION);
  s.arrhythmia(true);
  ExpectRoundTrip<SimTruthPubSubType>(s);
}

TEST(CdrRoundTrip, HealthAndPing) {
  Health h;
  FillHeader(h.header(), 13);
  h.node("imaging");
  h.status(NODE_DEGRADED);
  h.cpu_percent(12.5);
  h.rss_kb(40960);
  h.host("robot-cart");
  HostClockOffset o;
  o.host("imaging-cart");
  o.offset_ns(-40'012'345);
  o.delay_ns(350'000);
  o.exchanges(8);
  h.clock_offsets({o});
  h.detail("frame source stalled");
  ExpectRoundTrip<HealthPubSubType>(h);
  Ping p;
  FillHeader(p.header(), 14);
  p.payload({1, 2, 3, 4, 5});
  ExpectRoundTrip<PingPubSubType>(p);
}

TEST(CdrRoundTrip, ClockRequestAndReply) {
  ClockRequest q;
  FillHeader(q.header(), 15);
  q.responder("imaging");
  q.requester_host("robot-cart");
  q.t1_ns(1'700'000'000'123'456'789LL);
  ExpectRoundTrip<ClockRequestPubSubType>(q);
  ClockReply r;
  FillHeader(r.header(), 16);
  r.requester("motion-predictor");
  r.responder_host("imaging-cart");
  r.t1_ns(1'700'000'000'123'456'789LL);
  r.t2_ns(1'700'000'000'163'556'789LL);
  r.t3_ns(1'700'000'000'163'606'789LL);
  ExpectRoundTrip<ClockReplyPubSubType>(r);
}

}  // namespace
}  // namespace beatsync::idl
