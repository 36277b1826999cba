#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

#include <spdlog/spdlog.h>

#include <atomic>
#include <mutex>
#include <sstream>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/logging.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/realtime_start.hpp"
#include "profiles_lock.hpp"

namespace beatsync::dds::detail {

namespace {
std::int64_t SteadyNow() { return RealClock().SteadyNowNs(); }

std::string GuidText(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream out;
  out << guid;
  return out.str();
}

std::string GuidText(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  return GuidText(eprosima::fastrtps::rtps::iHandle2GUID(handle));
}

// Runs a node's callback on Fast DDS's thread. An exception must not escape into Fast DDS
// (std::terminate: an abort that leaves the shared-memory segments behind and says little):
// it is reported with its topic, and the node stops with exit code 1.
std::atomic<int> g_callback_failures_reported{0};

template <typename F>
void Guarded(const std::string& topic, const char* callback, F&& f) {
  std::atomic<int>& reported = g_callback_failures_reported;
  try {
    f();
    return;
  } catch (const std::exception& e) {
    if (reported++ < 5) spdlog::critical("topic '{}': {} threw: {}; stopping", topic, callback, e.what());
  } catch (...) {
    if (reported++ < 5) spdlog::critical("topic '{}': {} threw a non-standard exception; stopping", topic, callback);
  }
  Shutdown::RequestAfterFailure();
}
}  // namespace

std::int64_t ToNs(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<std::int64_t>(t.seconds()) * kNsPerSecond + t.nanosec();
}

eprosima::fastdds::dds::DataWriter* CreateWriter(Participant& participant, eprosima::fastdds::dds::Topic* topic,
                                                 const std::string& profile,
                                                 eprosima::fastdds::dds::DataWriterListener* listener) {
  std::unique_lock<std::mutex> profiles(ProfileManagerMutex());  // reads the profile maps
  auto* w = participant.publisher()->create_datawriter_with_profile(topic, profile, listener,
                                                                    eprosima::fastdds::dds::StatusMask::all());
  profiles.unlock();
  if (w == nullptr)
    throw DdsError("cannot create a writer on topic '" + topic->get_name() + "': no usable data_writer profile '" +
                   profile + "' in " + participant.options().profiles_dir);
  return w;
}

eprosima::fastdds::dds::DataReader* CreateReader(Participant& participant, eprosima::fastdds::dds::Topic* topic,
                                                 const std::string& profile,
                                                 eprosima::fastdds::dds::DataReaderListener* listener) {
  std::unique_lock<std::mutex> profiles(ProfileManagerMutex());  // reads the profile maps
  auto* r = participant.subscriber()->create_datareader_with_profile(topic, profile, listener,
                                                                     eprosima::fastdds::dds::StatusMask::all());
  profiles.unlock();
  if (r == nullptr)
    throw DdsError("cannot create a reader on topic '" + topic->get_name() + "': no usable data_reader profile '" +
                   profile + "' in " + participant.options().profiles_dir);
  return r;
}

void WriterEventListener::Emit(StreamEvent e) {
  e.topic = topic_;
  e.on_reader = false;
  e.steady_ns = SteadyNow();
  e.matched_count = matched.load();
  if (cb_) Guarded(topic_, "the writer's event handler", [&] { cb_(e); });
}

void WriterEventListener::OnWriteRefused(std::uint64_t seq) {
  const std::int32_t total = ++refused_;
  if (LogNthOccurrence(static_cast<std::uint64_t>(total)))
    spdlog::warn("topic '{}': Fast DDS refused the write of sample {} (lost; {} refused on this writer so far)",
                 topic_, seq, total);
  StreamEvent e;
  e.kind = StreamEventKind::kWriteRefused;
  e.total_count = total;
  e.count_change = 1;
  Emit(e);
}

void WriterEventListener::on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                                                 const eprosima::fastdds::dds::PublicationMatchedStatus& s) {
  matched = s.current_count;
  NoteDiscoveryActivity();  // a real-time node is raised once these stop (realtime_start.hpp)
  // Which pair matched, for a stream that a reader matched but never received (debug level).
  if (spdlog::should_log(spdlog::level::debug))
    spdlog::debug("topic '{}': writer {} {} reader {} ({} matched)", topic_, GuidText(writer->guid()),
                  s.current_count_change > 0 ? "matched" : "unmatched", GuidText(s.last_subscription_handle),
                  s.current_count);
  StreamEvent e;
  e.kind = s.current_count_change > 0 ? StreamEventKind::kMatched : StreamEventKind::kUnmatched;
  e.total_count = s.total_count;
  e.count_change = s.current_count_change;
  Emit(e);
}

void WriterEventListener::on_offered_deadline_missed(eprosima::fastdds::dds::DataWriter*,
                                                     const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& s) {
  StreamEvent e;
  e.kind = StreamEventKind::kDeadlineMissed;
  e.total_count = s.total_count;
  e.count_change = s.total_count_change;
  Emit(e);
}

void WriterEventListener::on_offered_incompatible_qos(
    eprosima::fastdds::dds::DataWriter*, const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& s) {
  StreamEvent e;
  e.kind = StreamEventKind::kIncompatibleQos;
  e.total_count = static_cast<std::int32_t>(s.total_count);
  e.count_change = static_cast<std::int32_t>(s.total_count_change);
  Emit(e);
}

void WriterEventListener::on_liveliness_lost(eprosima::fastdds::dds::DataWriter*,
                                             const eprosima::fastdds::dds::LivelinessLostStatus& s) {
  StreamEvent e;
  e.kind = StreamEventKind::kLivelinessLost;
  e.total_count = static_cast<std::int32_t>(s.total_count);
  e.count_change = static_cast<std::int32_t>(s.total_count_change);
  Emit(e);
}

void ReaderEventListener::Emit(StreamEvent e) {
  e.topic = topic_;
  e.on_reader = true;
  e.steady_ns = SteadyNow();
  e.matched_count = matched.load();
  e.alive_count = alive.load();
  if (cb_) Guarded(topic_, "the reader's event handler", [&] { cb_(e); });
}

void ReaderEventListener::on_data_available(eprosima::fastdds::dds::DataReader* reader) {
  if (on_data_) Guarded(topic_, "the sample handler", [&] { on_data_(reader); });
}

void ReaderEventListener::on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                                                  const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) {
  matched = s.current_count;
  NoteDiscoveryActivity();
  if (spdlog::should_log(spdlog::level::debug))
    spdlog::debug("topic '{}': reader {} {} writer {} ({} matched)", topic_, GuidText(reader->guid()),
                  s.current_count_change > 0 ? "matched" : "unmatched", GuidText(s.last_publication_handle),
                  s.current_count);
  StreamEvent e;
  e.kind = s.current_count_change > 0 ? StreamEventKind::kMatched : StreamEventKind::kUnmatched;
  e.total_count = s.total_count;
  e.count_change = s.current_count_change;
  Emit(e);
}

void ReaderEventListener::on_requested_deadline_missed(
    eprosima::fastdds::dds::DataReader*, const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s) {
  StreamEvent e;
  e.kind = StreamEventKind::kDeadlineMissed;
  e.total_count = s.total_count;
  e.count_change = s.total_count_change;
  Emit(e);
}

void ReaderEventListener::on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                                                const eprosima::fastdds::dds::LivelinessChangedStatus& s) {
  alive = s.alive_count;
  // A not-alive writer that is then removed changes only not_alive_count: nothing to report.
  if (s.alive_count_change == 0) return;
  StreamEvent e;
  e.kind = s.alive_count_change < 0 ? StreamEventKind::kLivelinessLost : StreamEventKind::kLivelinessGained;
  e.total_count = s.alive_count;
  e.count_change = s.alive_count_change;
  Emit(e);
}

void ReaderEventListener::on_sample_lost(eprosima::fastdds::dds::DataReader*,
                                         const eprosima::fastdds::dds::SampleLostStatus& s) {
  StreamEvent e;
  e.kind = StreamEventKind::kSampleLost;
  e.total_count = s.total_count;
  e.count_change = s.total_count_change;
  Emit(e);
}

void ReaderEventListener::on_requested_incompatible_qos(
    eprosima::fastdds::dds::DataReader*, const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s) {
  StreamEvent e;
  e.kind = StreamEventKind::kIncompatibleQos;
  e.total_count = static_cast<std::int32_t>(s.total_count);
  e.count_change = static_cast<std::int32_t>(s.total_count_change);
  Emit(e);
}

}  // namespace beatsync::dds::detail
