// A typed DataReader whose QoS is the XML profile named after its topic; samples and QoS
// events reach the node as callbacks (Fast DDS's listener thread) or by polling Take().
#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/topic.hpp"
#include "beatsync/common/dds/stream_event.hpp"

namespace beatsync::dds {

namespace detail {
class ReaderEventListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  ReaderEventListener(std::string topic, StreamEventCallback cb,
                      std::function<void(eprosima::fastdds::dds::DataReader*)> on_data)
      : topic_(std::move(topic)), cb_(std::move(cb)), on_data_(std::move(on_data)) {}
  void on_data_available(eprosima::fastdds::dds::DataReader*) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override;
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s) override;
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override;
  void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                      const eprosima::fastdds::dds::SampleLostStatus& s) override;
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader*,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s) override;
  std::atomic<int> matched{0};
  std::atomic<int> alive{0};

 private:
  void Emit(StreamEvent e);
  std::string topic_;
  StreamEventCallback cb_;
  std::function<void(eprosima::fastdds::dds::DataReader*)> on_data_;
};

eprosima::fastdds::dds::DataReader* CreateReader(Participant& participant,
                                                 eprosima::fastdds::dds::Topic* topic,
                                                 const std::string& profile,
                                                 eprosima::fastdds::dds::DataReaderListener* listener);
std::int64_t ToNs(const eprosima::fastrtps::rtps::Time_t& t);
}  // namespace detail

// What came with a sample besides its data.
struct ReceiveInfo {
  std::int64_t reception_ns = 0;  // Fast DDS's reception timestamp (system clock)
  std::int64_t source_ns = 0;     // the writer's source timestamp (system clock)
  // The GUID prefix of the writer's participant (Participant::ParticipantName tells its name).
  std::array<std::uint8_t, 12> writer_participant{};
};

template <typename PubSubT>
struct ReaderOptions {
  using Sample = typename PubSubT::type;
  // XML data_reader profile; empty means the topic's own name.
  std::string profile;
  // If set, called for every valid sample from Fast DDS's listener thread; else use Take().
  std::function<void(const Sample&, const ReceiveInfo&)> on_sample;
  // Deadline missed, liveliness lost/gained, matched/unmatched, sample lost, incompatible QoS.
  StreamEventCallback on_event;
};

template <typename PubSubT>
class Reader {
 public:
  using Sample = typename PubSubT::type;

  // A topic of the registry (beatsync/idl/topics.hpp): the type is checked at compile time.
  Reader(Participant& participant, const Topic<PubSubT>& topic, ReaderOptions<PubSubT> options)
      : Reader(participant, std::string(topic.name), std::move(options)) {}
  Reader(Participant& participant, const std::string& topic, ReaderOptions<PubSubT> options)
      : participant_(participant),
        topic_name_(topic),
        options_(std::move(options)),
        listener_(topic, options_.on_event, [this](eprosima::fastdds::dds::DataReader* r) { DeliverAll(r); }) {
    auto* t = participant.GetTopic<PubSubT>(topic);
    reader_ = detail::CreateReader(participant, t, options_.profile.empty() ? topic : options_.profile,
                                   &listener_);
  }
  ~Reader() {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Takes the next unread valid sample; false when there is none (polling mode).
  bool Take(Sample& out, ReceiveInfo* info = nullptr) { return TakeFrom(reader_, out, info); }

  const std::string& topic() const { return topic_name_; }
  int matched() const { return listener_.matched.load(); }
  int alive_writers() const { return listener_.alive.load(); }
  eprosima::fastdds::dds::DataReader* raw() const { return reader_; }

 private:
  static bool TakeFrom(eprosima::fastdds::dds::DataReader* reader, Sample& out, ReceiveInfo* info) {
    eprosima::fastdds::dds::SampleInfo si;
    while (reader->take_next_sample(&out, &si) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!si.valid_data) continue;
      if (info != nullptr) {
        info->reception_ns = detail::ToNs(si.reception_timestamp);
        info->source_ns = detail::ToNs(si.source_timestamp);
        const auto& prefix = si.sample_identity.writer_guid().guidPrefix.value;
        std::copy(std::begin(prefix), std::end(prefix), info->writer_participant.begin());
      }
      return true;
    }
    return false;
  }

  // Runs on Fast DDS's thread with the reader it fired for (reader_ may not be assigned yet).
  void DeliverAll(eprosima::fastdds::dds::DataReader* reader) {
    if (!options_.on_sample) return;
    Sample s;
    ReceiveInfo info;
    while (TakeFrom(reader, s, &info)) options_.on_sample(s, info);
  }

  Participant& participant_;
  std::string topic_name_;
  ReaderOptions<PubSubT> options_;
  detail::ReaderEventListener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace beatsync::dds
