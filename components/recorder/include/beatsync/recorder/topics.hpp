// Every topic of the system as a recording table: its IDL type, its table name, and its
// fields decoded into columns. One list, used by the recorder (what to subscribe to and how to
// store it), by beatsync-replay (how to write it back) and by the run report (what to query).
//
// Each table's columns are: reception_ns (when the recorder took the sample, system clock),
// the header (stamp_acquired_ns, stamp_published_ns, seq, source_id), the type's own fields
// (enums as their IDL names, sequences of numbers as little-endian float32/float64 blobs, big
// byte sequences only by their length), and cdr: the whole sample, CDR-serialised, for replay.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "beatsync/common/error.hpp"
#include "beatsync/idl/DiagnosticsPubSubTypes.h"
#include "beatsync/idl/EcgPubSubTypes.h"
#include "beatsync/idl/ImagingPubSubTypes.h"
#include "beatsync/idl/MotionPubSubTypes.h"
#include "beatsync/idl/RobotPubSubTypes.h"
#include "beatsync/idl/SafetyPubSubTypes.h"
#include "beatsync/idl/SimPubSubTypes.h"
#include "beatsync/idl/TeleopPubSubTypes.h"
#include "beatsync/recorder/sqlite_store.hpp"

namespace beatsync::recorder {

const char* ToString(idl::SafetyModeKind k);
const char* ToString(idl::CardiacStateKind k);
const char* ToString(idl::EcgWaveKind k);
const char* ToString(idl::NodeStatusKind k);

// health's clock_offsets column: "HOST OFFSET_NS DELAY_NS EXCHANGES" per host, ';' between.
std::string FormatClockOffsets(const std::vector<idl::HostClockOffset>& offsets);

// robot/state -> robot_state.
std::string TableName(const std::string& topic);

// A type's fields as columns, with the functions that read them from a sample.
template <typename Sample>
class Fields {
 public:
  Fields& Int(std::string name, std::function<std::int64_t(const Sample&)> get) {
    return Add(std::move(name), ColumnType::kInteger, [get](const Sample& s) { return Value(get(s)); });
  }
  Fields& Real(std::string name, std::function<double(const Sample&)> get) {
    return Add(std::move(name), ColumnType::kReal, [get](const Sample& s) { return Value(get(s)); });
  }
  Fields& Text(std::string name, std::function<std::string(const Sample&)> get) {
    return Add(std::move(name), ColumnType::kText, [get](const Sample& s) { return Value(get(s)); });
  }
  template <typename Number>
  Fields& Numbers(std::string name, std::function<const std::vector<Number>&(const Sample&)> get) {
    static_assert(std::is_same_v<Number, float> || std::is_same_v<Number, double>, "float32 or float64 sequences");
    Add(std::move(name), ColumnType::kBlob, [get](const Sample& s) {
      const auto& v = get(s);
      Blob b(v.size() * sizeof(Number));
      if (!v.empty()) std::memcpy(b.data(), v.data(), b.size());
      return Value(std::move(b));
    });
    columns_.back().element = std::is_same_v<Number, float> ? BlobElement::kFloat32 : BlobElement::kFloat64;
    return *this;
  }
  const std::vector<Column>& columns() const { return columns_; }
  const std::vector<std::function<Value(const Sample&)>>& getters() const { return getters_; }

 private:
  Fields& Add(std::string name, ColumnType type, std::function<Value(const Sample&)> get) {
    columns_.push_back({std::move(name), type});
    getters_.push_back(std::move(get));
    return *this;
  }
  std::vector<Column> columns_;
  std::vector<std::function<Value(const Sample&)>> getters_;
};

// One topic: its name, type and decoded fields.
template <typename PubSubT>
struct TopicBinding {
  using PubSub = PubSubT;
  using Sample = typename PubSubT::type;
  std::string topic;
  Fields<Sample> fields;
  // Maps every time stamp of a sample (system clock, ns) through `map`: replay moves a
  // recorded run to now. The header's stamp_acquired_ns always; the type's own *_ns fields too.
  std::function<void(Sample&, const std::function<std::int64_t(std::int64_t)>&)> retime_fields;

  void Retime(Sample& s, const std::function<std::int64_t(std::int64_t)>& map) const {
    s.header().stamp_acquired_ns(map(s.header().stamp_acquired_ns()));
    if (retime_fields) retime_fields(s, map);
  }

  std::string table() const { return TableName(topic); }

  // All columns of the topic's table, in order.
  std::vector<Column> Columns() const {
    std::vector<Column> c = {{"reception_ns", ColumnType::kInteger},   {"stamp_acquired_ns", ColumnType::kInteger},
                             {"stamp_published_ns", ColumnType::kInteger}, {"seq", ColumnType::kInteger},
                             {"source_id", ColumnType::kText}};
    for (const auto& f : fields.columns()) c.push_back(f);
    c.push_back({"cdr", ColumnType::kBlob});
    return c;
  }

  // The row of a sample: every column of Columns(), the cdr last unless `with_cdr` is false.
  std::vector<Value> Values(const Sample& s, std::int64_t reception_ns, bool with_cdr = true) const {
    std::vector<Value> v;
    v.reserve(fields.getters().size() + 6);
    v.emplace_back(reception_ns);
    v.emplace_back(static_cast<std::int64_t>(s.header().stamp_acquired_ns()));
    v.emplace_back(static_cast<std::int64_t>(s.header().stamp_published_ns()));
    v.emplace_back(static_cast<std::int64_t>(s.header().seq()));
    v.emplace_back(s.header().source_id());
    for (const auto& g : fields.getters()) v.push_back(g(s));
    if (with_cdr) v.emplace_back(Serialize(s));
    return v;
  }

  static Blob Serialize(const Sample& s) {
    PubSubT type;
    auto& sample = const_cast<Sample&>(s);  // Fast DDS 2.9's serialize takes void*
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
    if (!type.serialize(&sample, &payload)) throw InputError("cannot serialise a " + std::string(type.getName()) + " sample");
    return Blob(payload.data, payload.data + payload.length);
  }

  // Throws InputError naming the topic if the bytes are not a sample of this type.
  static void Deserialize(const Blob& cdr, Sample* out, const std::string& where) {
    PubSubT type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(cdr.size()));
    if (!cdr.empty()) std::memcpy(payload.data, cdr.data(), cdr.size());
    payload.length = static_cast<std::uint32_t>(cdr.size());
    bool ok = false;
    try {
      ok = type.deserialize(&payload, out);
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok) throw InputError(where + ": the cdr column does not hold a " + std::string(type.getName()) + " sample");
  }
};

TopicBinding<idl::UsFramePubSubType> UsFrameTopic();
TopicBinding<idl::PoiMeasurementPubSubType> UsPoiTopic();
TopicBinding<idl::EcgSamplesPubSubType> EcgSamplesTopic();
TopicBinding<idl::EcgWavePubSubType> EcgWaveTopic();
TopicBinding<idl::HeartStatePubSubType> HeartStateTopic();
TopicBinding<idl::PredictedMotionPubSubType> MotionPredictedTopic();
TopicBinding<idl::SurgeonCommandPubSubType> SurgeonCommandTopic();
TopicBinding<idl::HapticFeedbackPubSubType> HapticFeedbackTopic();
TopicBinding<idl::RobotStatePubSubType> RobotStateTopic();
TopicBinding<idl::RobotCommandPubSubType> RobotCommandTopic();
TopicBinding<idl::SafetyModePubSubType> SafetyModeTopic();
TopicBinding<idl::SecurityEventPubSubType> SecurityEventTopic();
TopicBinding<idl::SimTruthPubSubType> SimTruthTopic();
TopicBinding<idl::HealthPubSubType> HealthTopic();
TopicBinding<idl::ClockRequestPubSubType> ClockRequestTopic();
TopicBinding<idl::ClockReplyPubSubType> ClockReplyTopic();
TopicBinding<idl::PingPubSubType> PingTopic();

// Calls visit(binding) for every topic of the system, in docs/topics.md's order.
template <typename Visitor>
void ForEachTopic(Visitor&& visit) {
  visit(UsFrameTopic());
  visit(UsPoiTopic());
  visit(EcgSamplesTopic());
  visit(EcgWaveTopic());
  visit(HeartStateTopic());
  visit(MotionPredictedTopic());
  visit(SurgeonCommandTopic());
  visit(HapticFeedbackTopic());
  visit(RobotStateTopic());
  visit(RobotCommandTopic());
  visit(SafetyModeTopic());
  visit(SecurityEventTopic());
  visit(SimTruthTopic());
  visit(HealthTopic());
  visit(ClockRequestTopic());
  visit(ClockReplyTopic());
  visit(PingTopic());
}

// The names of all topics, in that order.
std::vector<std::string> AllTopics();

}  // namespace beatsync::recorder
