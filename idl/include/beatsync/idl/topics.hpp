// The topic registry: every topic of the system with its type, its QoS profile (named after
// the topic in config/dds/*.xml) and who writes and reads it. Every node, the recorder, replay
// and the safety monitor name topics through this list and nowhere else; docs/topics.md is
// checked against it (tests/unit/idl/topics_test.cpp).
#pragma once

#include <string>
#include <vector>

#include "beatsync/common/dds/topic.hpp"
#include "beatsync/idl/DiagnosticsPubSubTypes.h"
#include "beatsync/idl/EcgPubSubTypes.h"
#include "beatsync/idl/ImagingPubSubTypes.h"
#include "beatsync/idl/MotionPubSubTypes.h"
#include "beatsync/idl/RobotPubSubTypes.h"
#include "beatsync/idl/SafetyPubSubTypes.h"
#include "beatsync/idl/SimPubSubTypes.h"
#include "beatsync/idl/TeleopPubSubTypes.h"

namespace beatsync::topics {

using dds::Topic;

inline constexpr Topic<idl::UsFramePubSubType> kUsFrame{
    "us/frame", "UsFrame", "simulator (or scanner bridge)", "imaging, recorder"};
inline constexpr Topic<idl::PoiMeasurementPubSubType> kUsPoi{
    "us/poi", "PoiMeasurement", "imaging", "motion_predictor, controller, safety_monitor, recorder"};
inline constexpr Topic<idl::EcgSamplesPubSubType> kEcgSamples{
    "ecg/samples", "EcgSamples", "simulator (or ECG source)", "ecg_detector, recorder"};
inline constexpr Topic<idl::EcgWavePubSubType> kEcgWave{
    "ecg/wave", "EcgWave", "ecg_detector", "motion_predictor, safety_monitor, recorder"};
inline constexpr Topic<idl::HeartStatePubSubType> kHeartState{
    "heart/state", "HeartState", "safety_monitor", "controller, motion_predictor, recorder"};
inline constexpr Topic<idl::PredictedMotionPubSubType> kMotionPredicted{
    "motion/predicted", "PredictedMotion", "motion_predictor", "controller, recorder"};
inline constexpr Topic<idl::SurgeonCommandPubSubType> kSurgeonCommand{
    "surgeon/command", "SurgeonCommand", "haptic_master", "controller, safety_monitor, recorder"};
inline constexpr Topic<idl::HapticFeedbackPubSubType> kHapticFeedback{
    "haptic/feedback", "HapticFeedback", "controller", "haptic_master, recorder"};
inline constexpr Topic<idl::RobotStatePubSubType> kRobotState{
    "robot/state", "RobotState", "robot", "controller, motion_predictor, safety_monitor, recorder"};
inline constexpr Topic<idl::RobotCommandPubSubType> kRobotCommand{
    "robot/command", "RobotCommand", "controller (primary, backup)", "robot, safety_monitor, recorder"};
inline constexpr Topic<idl::SafetyModePubSubType> kSafetyMode{
    "safety/mode", "SafetyMode", "safety_monitor", "every node, recorder"};
inline constexpr Topic<idl::SecurityEventPubSubType> kSecurityEvent{
    "security/event", "SecurityEvent", "safety_monitor", "recorder"};
inline constexpr Topic<idl::SimTruthPubSubType> kSimTruth{
    "sim/truth", "SimTruth", "simulator", "recorder (evaluation only)"};
inline constexpr Topic<idl::HealthPubSubType> kHealth{
    "health", "Health", "every node", "every node, safety_monitor, recorder"};
inline constexpr Topic<idl::ClockRequestPubSubType> kClockRequest{
    "clock/request", "ClockRequest", "every node", "every node, recorder"};
inline constexpr Topic<idl::ClockReplyPubSubType> kClockReply{
    "clock/reply", "ClockReply", "every node", "every node, recorder"};
inline constexpr Topic<idl::PingPubSubType> kPing{
    "ping", "Ping", "beatsync-ping pub, pingpong", "beatsync-ping sub, echo"};
inline constexpr Topic<idl::PingPubSubType> kPingEcho{
    "ping/echo", "Ping", "beatsync-ping echo", "beatsync-ping pingpong"};

// robot/command's writers: exclusive ownership, the primary's strength above the backup's
// (config/dds/control.xml). The profile names of each role.
inline constexpr const char* kRobotCommandPrimaryProfile = "robot/command.primary";
inline constexpr const char* kRobotCommandBackupProfile = "robot/command.backup";
// The names the manifests give the controllers: the only writers of robot/command the robot
// and the safety monitor accept by default (their command_writers parameter).
inline const std::vector<std::string> kRobotCommandWriters = {"controller-primary", "controller-backup"};

// Calls f(topic) for every topic of the system, in the order above.
template <typename F>
void ForEachTopic(F&& f) {
  f(kUsFrame);
  f(kUsPoi);
  f(kEcgSamples);
  f(kEcgWave);
  f(kHeartState);
  f(kMotionPredicted);
  f(kSurgeonCommand);
  f(kHapticFeedback);
  f(kRobotState);
  f(kRobotCommand);
  f(kSafetyMode);
  f(kSecurityEvent);
  f(kSimTruth);
  f(kHealth);
  f(kClockRequest);
  f(kClockReply);
  f(kPing);
  f(kPingEcho);
}

}  // namespace beatsync::topics
