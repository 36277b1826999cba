// A typed DataWriter whose QoS is the XML profile named after its topic.
#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include <atomic>
#include <cstdint>
#include <string>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/fault_injection.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/topic.hpp"
#include "beatsync/common/dds/stream_event.hpp"

namespace beatsync::dds {

struct WriterOptions {
  // Written into every sample's header.source_id.
  std::string source_id;
  // XML data_writer profile; empty means the topic's own name.
  std::string profile;
  // Called from Fast DDS's thread on offered-deadline-missed, matched, unmatched, liveliness lost.
  StreamEventCallback on_event;
};

namespace detail {
class WriterEventListener : public eprosima::fastdds::dds::DataWriterListener {
 public:
  WriterEventListener(std::string topic, StreamEventCallback cb) : topic_(std::move(topic)), cb_(std::move(cb)) {}
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;
  void on_offered_deadline_missed(eprosima::fastdds::dds::DataWriter*,
                                  const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& s) override;
  void on_offered_incompatible_qos(eprosima::fastdds::dds::DataWriter*,
                                   const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& s) override;
  void on_liveliness_lost(eprosima::fastdds::dds::DataWriter*,
                          const eprosima::fastdds::dds::LivelinessLostStatus& s) override;
  // Fast DDS refused sample `seq` (write() returned false): logged with the topic (the first
  // five, then every hundredth) and raised as a kWriteRefused event. Its number stays used, so
  // that readers see the gap: the sample was due and never went out.
  void OnWriteRefused(std::uint64_t seq);
  std::atomic<int> matched{0};

 private:
  void Emit(StreamEvent e);
  std::atomic<std::int32_t> refused_{0};
  std::string topic_;
  StreamEventCallback cb_;
};

// Creates the DataWriter from the profile; throws DdsError naming topic and profile.
eprosima::fastdds::dds::DataWriter* CreateWriter(Participant& participant,
                                                 eprosima::fastdds::dds::Topic* topic,
                                                 const std::string& profile,
                                                 eprosima::fastdds::dds::DataWriterListener* listener);
}  // namespace detail

// Writer<idl::RobotStatePubSubType>: fills header.seq, header.source_id and
// header.stamp_published_ns on every Write; the caller sets header.stamp_acquired_ns.
template <typename PubSubT>
class Writer {
 public:
  using Sample = typename PubSubT::type;

  // A topic of the registry (beatsync/idl/topics.hpp): the type is checked at compile time.
  Writer(Participant& participant, const Topic<PubSubT>& topic, const Clock& clock, WriterOptions options)
      : Writer(participant, std::string(topic.name), clock, std::move(options)) {}
  Writer(Participant& participant, const std::string& topic, const Clock& clock, WriterOptions options)
      : participant_(participant),
        clock_(clock),
        topic_name_(topic),
        options_(std::move(options)),
        listener_(topic, options_.on_event) {
    auto* t = participant.GetTopic<PubSubT>(topic);
    writer_ = detail::CreateWriter(participant, t, options_.profile.empty() ? topic : options_.profile,
                                   &listener_);
  }
  ~Writer() { participant_.publisher()->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Stamps and writes; returns false if Fast DDS refused the sample. A drill's silence of the
  // topic (a node started with --faults) drops the write: nothing is stamped or sent.
  // A drill's block of the topic's writes holds the stamped sample until the block ends.
  bool Write(Sample& sample) {
    const bool faults = NodeFaults() != nullptr;  // a normal run has none: no lookups
    if (faults && NodeFaultSilenced(topic_name_)) return true;
    sample.header().seq(next_seq_++);
    sample.header().source_id(options_.source_id);
    sample.header().stamp_published_ns(clock_.SystemNowNs());
    if (faults) NodeFaultWaitOutWriteBlock(topic_name_);
    const bool written = writer_->write(&sample);
    if (!written) listener_.OnWriteRefused(sample.header().seq());
    return written;
  }

  const std::string& topic() const { return topic_name_; }
  std::uint64_t next_seq() const { return next_seq_; }
  int matched() const { return listener_.matched.load(); }
  eprosima::fastdds::dds::DataWriter* raw() const { return writer_; }

 private:
  Participant& participant_;
  const Clock& clock_;
  std::string topic_name_;
  WriterOptions options_;
  detail::WriterEventListener listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::uint64_t next_seq_ = 0;
};

}  // namespace beatsync::dds
