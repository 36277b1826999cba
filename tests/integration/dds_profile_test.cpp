// The XML profiles in config/dds are the ones in effect: transports (nothing leaves the host),
// per-topic QoS, and a clear error for a profile that does not exist.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/idl/DiagnosticsPubSubTypes.h"
#include "beatsync/idl/EcgPubSubTypes.h"
#include "beatsync/idl/ImagingPubSubTypes.h"
#include "beatsync/idl/MotionPubSubTypes.h"
#include "beatsync/idl/RobotPubSubTypes.h"
#include "beatsync/idl/SafetyPubSubTypes.h"
#include "beatsync/idl/SimPubSubTypes.h"
#include "beatsync/idl/TeleopPubSubTypes.h"
#include "beatsync/idl/topics.hpp"
#include "test_support.hpp"
#include "dds_test_participant.hpp"

namespace beatsync::dds {
namespace {

using namespace std::chrono_literals;
namespace rtps = eprosima::fastdds::rtps;

// Domains used by this file's tests (each test file has its own range).
constexpr int kDomainTransports = 140;
constexpr int kDomainDiscovery = 141;
constexpr int kDomainQos = 142;
// Tests that send samples have a domain each: ctest runs this file's tests side by side, and a
// shared domain lets one test's writer reach the other's reader (a count off by the other's).
constexpr int kDomainAllTopics = 143;
constexpr int kDomainMissing = 144;
constexpr int kDomainFlow = 145;
constexpr int kDomainThrows = 146;
constexpr int kDomainHealthNodes = 147;

ParticipantOptions SingleHost(int domain, const std::string& name) {
  return testing::TestParticipantOptions(domain, name, "single_host");
}

TEST(DdsProfile, SingleHostTransportsAreShmAndLoopbackOnly) {
  auto p = Participant::Create(SingleHost(kDomainTransports, "transports"));
  const auto qos = p->raw()->get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports) << "builtin transports would add every interface";
  int shm = 0, udp = 0;
  for (const auto& t : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(t)) {
      ++shm;
    } else if (auto u = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(t)) {
      ++udp;
      ASSERT_EQ(u->interfaceWhiteList.size(), 1u);
      EXPECT_EQ(u->interfaceWhiteList[0], "127.0.0.1");
    } else {
      ADD_FAILURE() << "unexpected transport in single_host";
    }
  }
  EXPECT_EQ(shm, 1);
  EXPECT_EQ(udp, 1);
  EXPECT_EQ(qos.name().to_string(), "transports");
}

// A second participant sees only loopback and shared-memory locators announced by the first.
class LocatorCollector : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    if (info.info.m_participantName.to_string() != "announcer") return;
    std::lock_guard<std::mutex> lock(mutex);
    auto add = [&](const eprosima::fastrtps::ResourceLimitedVector<eprosima::fastrtps::rtps::Locator_t>& v) {
      for (const auto& l : v) locators.push_back(l);
    };
    add(info.info.metatraffic_locators.unicast);
    add(info.info.metatraffic_locators.multicast);
    add(info.info.default_locators.unicast);
    add(info.info.default_locators.multicast);
    found = true;
    cv.notify_all();
  }
  std::mutex mutex;
  std::condition_variable cv;
  bool found = false;
  std::vector<eprosima::fastrtps::rtps::Locator_t> locators;
};

TEST(DdsProfile, AnnouncedLocatorsStayOnThisHost) {
  auto announcer = Participant::Create(SingleHost(kDomainDiscovery, "announcer"));
  LoadProfiles(testing::ConfigDir() + "/dds");
  auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
  eprosima::fastdds::dds::DomainParticipantQos qos;
  ASSERT_EQ(factory->get_participant_qos_from_profile("single_host", qos), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  LocatorCollector collector;
  auto* observer = factory->create_participant(kDomainDiscovery, qos, &collector);
  ASSERT_NE(observer, nullptr);
  {
    std::unique_lock<std::mutex> lock(collector.mutex);
    ASSERT_TRUE(collector.cv.wait_for(lock, 10s, [&] { return collector.found; })) << "announcer never discovered";
  }
  factory->delete_participant(observer);
  ASSERT_FALSE(collector.locators.empty());
  for (const auto& l : collector.locators) {
    if (l.kind == LOCATOR_KIND_SHM) continue;
    ASSERT_EQ(l.kind, LOCATOR_KIND_UDPv4) << "unexpected locator kind " << l.kind;
    EXPECT_TRUE(eprosima::fastrtps::rtps::IPLocator::isLocal(l) ||
                eprosima::fastrtps::rtps::IPLocator::toIPv4string(l) == "127.0.0.1")
        << "announced a locator off this host: " << eprosima::fastrtps::rtps::IPLocator::toIPv4string(l);
    EXPECT_FALSE(eprosima::fastrtps::rtps::IPLocator::isMulticast(l))
        << "UDP multicast would leave through the interfaces: " << eprosima::fastrtps::rtps::IPLocator::toIPv4string(l);
  }
}

// The profile of a frame writer is its base profile with a larger shared-memory segment: the
// same transports otherwise, the same discovery (so the two never drift apart).
TEST(DdsProfile, AFramesProfileIsItsBaseWithALargerSegment) {
  LoadProfiles(testing::ConfigDir() + "/dds");
  auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
  for (const std::string base : {"single_host", "imaging_cart", "imaging_cart_ds"}) {
    SCOPED_TRACE(base);
    eprosima::fastdds::dds::DomainParticipantQos base_qos, frames_qos;
    ASSERT_EQ(factory->get_participant_qos_from_profile(base, base_qos), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    ASSERT_EQ(factory->get_participant_qos_from_profile(base + "_frames", frames_qos),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    const auto& bt = base_qos.transport().user_transports;
    const auto& ft = frames_qos.transport().user_transports;
    ASSERT_EQ(bt.size(), ft.size());
    for (std::size_t i = 0; i < bt.size(); ++i) {
      auto bs = std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(bt[i]);
      auto fs = std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(ft[i]);
      ASSERT_EQ(bs == nullptr, fs == nullptr) << "transport " << i << " differs in kind";
      if (bs) {
        EXPECT_EQ(bs->segment_size(), 8u << 20);
        EXPECT_EQ(fs->segment_size(), 64u << 20);
        EXPECT_EQ(bs->port_queue_capacity(), fs->port_queue_capacity());
      } else {
        auto bu = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(bt[i]);
        auto fu = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(ft[i]);
        ASSERT_TRUE(bu && fu);
        EXPECT_EQ(bu->interfaceWhiteList, fu->interfaceWhiteList);
      }
    }
    EXPECT_EQ(base_qos.transport().use_builtin_transports, frames_qos.transport().use_builtin_transports);
    EXPECT_TRUE(base_qos.wire_protocol().builtin.discovery_config == frames_qos.wire_protocol().builtin.discovery_config);
  }
}

// A controller's profile is its base profile without shared memory: a controller killed while
// one of its threads holds one of its shared-memory ports' locks would hold every write to that
// port, the other controller's inputs among them, for the lock's 1 s timeout. The same UDP
// transport and discovery otherwise.
TEST(DdsProfile, AControllersProfileIsItsBaseWithoutSharedMemory) {
  LoadProfiles(testing::ConfigDir() + "/dds");
  auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
  for (const std::string base : {"single_host", "robot_cart", "robot_cart_ds"}) {
    SCOPED_TRACE(base);
    eprosima::fastdds::dds::DomainParticipantQos base_qos, controller_qos;
    ASSERT_EQ(factory->get_participant_qos_from_profile(base, base_qos), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    ASSERT_EQ(factory->get_participant_qos_from_profile(base + "_controller", controller_qos),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    std::vector<std::shared_ptr<rtps::UDPv4TransportDescriptor>> base_udp, controller_udp;
    for (const auto& t : base_qos.transport().user_transports)
      if (auto u = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(t)) base_udp.push_back(u);
    for (const auto& t : controller_qos.transport().user_transports) {
      EXPECT_EQ(std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(t), nullptr) << "shared memory in a controller's profile";
      if (auto u = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(t)) controller_udp.push_back(u);
    }
    ASSERT_EQ(controller_udp.size(), 1u);
    ASSERT_EQ(base_udp.size(), 1u);
    EXPECT_EQ(controller_qos.transport().user_transports.size(), 1u);
    EXPECT_EQ(controller_udp[0]->interfaceWhiteList, base_udp[0]->interfaceWhiteList);
    EXPECT_FALSE(controller_qos.transport().use_builtin_transports);
    EXPECT_TRUE(base_qos.wire_protocol().builtin.discovery_config == controller_qos.wire_protocol().builtin.discovery_config);
  }
}

TEST(DdsProfile, TopicQosComesFromXml) {
  RealClock clock;
  auto p = Participant::Create(SingleHost(kDomainQos, "qos"));
  Writer<idl::PingPubSubType> ping(*p, "ping", clock, {"t", "", {}});
  EXPECT_EQ(ping.raw()->get_qos().deadline().period, eprosima::fastrtps::Duration_t(0, 20'000'000u));
  EXPECT_EQ(ping.raw()->get_qos().reliability().kind, eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(ping.raw()->get_qos().liveliness().kind, eprosima::fastdds::dds::AUTOMATIC_LIVELINESS_QOS);

  Writer<idl::RobotCommandPubSubType> primary(*p, "robot/command", clock, {"t", "robot/command.primary", {}});
  Writer<idl::RobotCommandPubSubType> backup(*p, "robot/command", clock, {"t", "robot/command.backup", {}});
  EXPECT_EQ(primary.raw()->get_qos().ownership().kind, eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS);
  EXPECT_EQ(primary.raw()->get_qos().ownership_strength().value, 100u);
  EXPECT_EQ(backup.raw()->get_qos().ownership_strength().value, 50u);
  Reader<idl::RobotCommandPubSubType> cmd(*p, "robot/command", {});
  EXPECT_EQ(cmd.raw()->get_qos().ownership().kind, eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS);

  Writer<idl::SafetyModePubSubType> mode(*p, "safety/mode", clock, {"t", "", {}});
  EXPECT_EQ(mode.raw()->get_qos().reliability().kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(mode.raw()->get_qos().durability().kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
}

template <typename PubSubT>
void ExpectBothProfiles(Participant& p, const Clock& clock, const std::string& topic) {
  SCOPED_TRACE(topic);
  EXPECT_NO_THROW({ Reader<PubSubT> r(p, topic, {}); });
  if (topic != "robot/command") {
    EXPECT_NO_THROW({ Writer<PubSubT> w(p, topic, clock, {"t", "", {}}); });
  }
}

TEST(DdsProfile, EveryTopicHasReaderAndWriterProfiles) {
  RealClock clock;
  auto p = Participant::Create(SingleHost(kDomainAllTopics, "all-topics"));
  ExpectBothProfiles<idl::UsFramePubSubType>(*p, clock, "us/frame");
  ExpectBothProfiles<idl::PoiMeasurementPubSubType>(*p, clock, "us/poi");
  ExpectBothProfiles<idl::EcgSamplesPubSubType>(*p, clock, "ecg/samples");
  ExpectBothProfiles<idl::EcgWavePubSubType>(*p, clock, "ecg/wave");
  ExpectBothProfiles<idl::HeartStatePubSubType>(*p, clock, "heart/state");
  ExpectBothProfiles<idl::PredictedMotionPubSubType>(*p, clock, "motion/predicted");
  ExpectBothProfiles<idl::SurgeonCommandPubSubType>(*p, clock, "surgeon/command");
  ExpectBothProfiles<idl::HapticFeedbackPubSubType>(*p, clock, "haptic/feedback");
  ExpectBothProfiles<idl::RobotStatePubSubType>(*p, clock, "robot/state");
  ExpectBothProfiles<idl::RobotCommandPubSubType>(*p, clock, "robot/command");
  ExpectBothProfiles<idl::SafetyModePubSubType>(*p, clock, "safety/mode");
  ExpectBothProfiles<idl::SimTruthPubSubType>(*p, clock, "sim/truth");
  ExpectBothProfiles<idl::HealthPubSubType>(*p, clock, "health");
}

TEST(DdsProfile, MissingProfilesAreClearErrors) {
  ParticipantOptions bad = SingleHost(kDomainMissing, "bad");
  bad.profile = "no_such_profile";
  try {
    Participant::Create(bad);
    FAIL();
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_profile"), std::string::npos) << e.what();
  }
  RealClock clock;
  auto p = Participant::Create(SingleHost(kDomainMissing, "bad-topic"));
  try {
    Writer<idl::PingPubSubType> w(*p, "not/a/topic", clock, {"t", "", {}});
    FAIL();
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("not/a/topic"), std::string::npos) << e.what();
  }
  ParticipantOptions nodir = SingleHost(kDomainMissing, "nodir");
  nodir.profiles_dir = "/nonexistent/dds";
  EXPECT_THROW(Participant::Create(nodir), DdsError);
}

// The reader's matched count after up to 2 s for a writer to match.
int MatchedAfterWaiting(const Reader<idl::PingPubSubType>& reader) {
  for (int i = 0; i < 200 && reader.matched() == 0; ++i) std::this_thread::sleep_for(10ms);
  return reader.matched();
}

// Writes `count` pings 5 ms apart, each stamped now; `last` is the last one as written.
void WritePings(Writer<idl::PingPubSubType>& writer, RealClock& clock, int count, idl::Ping* last) {
  for (int i = 0; i < count; ++i) {
    last->header().stamp_acquired_ns(clock.SystemNowNs());
    ASSERT_TRUE(writer.Write(*last));
    std::this_thread::sleep_for(5ms);
  }
}

TEST(DdsProfile, SampleAndEventsFlowInProcess) {
  RealClock clock;
  auto p = Participant::Create(SingleHost(kDomainFlow, "flow"));
  std::atomic<int> got{0};
  std::atomic<std::uint64_t> last_seq{0};
  StreamEventQueue events;
  ReaderOptions<idl::PingPubSubType> ro;
  ro.on_sample = [&](const idl::Ping& s, const ReceiveInfo&) {
    last_seq = s.header().seq();
    ++got;
  };
  ro.on_event = events.Callback();
  Reader<idl::PingPubSubType> reader(*p, "ping", ro);
  Writer<idl::PingPubSubType> writer(*p, "ping", clock, {"flow.writer", "", {}});
  ASSERT_EQ(MatchedAfterWaiting(reader), 1);
  idl::Ping s;
  ASSERT_NO_FATAL_FAILURE(WritePings(writer, clock, 10, &s));
  for (int i = 0; i < 100 && got < 10; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(got.load(), 10);
  EXPECT_EQ(last_seq.load(), 9u);
  EXPECT_EQ(s.header().source_id(), "flow.writer");
  // No more samples: the 20 ms deadline must fire.
  std::this_thread::sleep_for(100ms);
  bool deadline = false;
  for (const auto& e : events.Drain()) deadline = deadline || e.kind == StreamEventKind::kDeadlineMissed;
  EXPECT_TRUE(deadline);
}

// health is keyed by node: every reader of it keeps one instance per node. Fast DDS's default
// resource limits keep 10 instances, so with 11 nodes (the system and its console) one node's
// health never reached the recorder, the console or the nodes' clock sync, a different node
// each run. Each health reader profile must take a whole system's nodes.
TEST(DdsProfile, EveryHealthReaderTakesEveryNodesHealth) {
  constexpr int kNodes = 40;
  RealClock clock;
  auto p = Participant::Create(SingleHost(kDomainHealthNodes, "health-nodes"));
  std::mutex mutex;
  std::map<std::string, std::set<std::string>> nodes_seen;  // reader profile -> nodes
  std::vector<std::unique_ptr<Reader<idl::HealthPubSubType>>> readers;
  for (const std::string profile : {"health", "recorder/health", "console/health"}) {
    ReaderOptions<idl::HealthPubSubType> ro;
    ro.profile = profile;
    ro.on_sample = [&, profile](const idl::Health& h, const ReceiveInfo&) {
      std::lock_guard<std::mutex> lock(mutex);
      nodes_seen[profile].insert(h.node());
    };
    readers.push_back(std::make_unique<Reader<idl::HealthPubSubType>>(*p, topics::kHealth, ro));
  }
  std::vector<std::unique_ptr<Writer<idl::HealthPubSubType>>> writers;
  for (int i = 0; i < kNodes; ++i)
    writers.push_back(std::make_unique<Writer<idl::HealthPubSubType>>(*p, topics::kHealth, clock,
                                                                       WriterOptions{"node-" + std::to_string(i), "", {}}));
  for (int i = 0; i < 200 && readers.back()->matched() < kNodes; ++i) std::this_thread::sleep_for(10ms);
  for (const auto& r : readers) ASSERT_EQ(r->matched(), kNodes);
  // Two reports from each node, as its 2 Hz health would send them.
  for (int round = 0; round < 2; ++round)
    for (int i = 0; i < kNodes; ++i) {
      idl::Health h;
      h.node("node-" + std::to_string(i));
      h.header().stamp_acquired_ns(clock.SystemNowNs());
      ASSERT_TRUE(writers[static_cast<std::size_t>(i)]->Write(h));
    }
  const auto all_seen = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    for (const std::string profile : {"health", "recorder/health", "console/health"})
      if (nodes_seen[profile].size() < static_cast<std::size_t>(kNodes)) return false;
    return true;
  };
  for (int i = 0; i < 300 && !all_seen(); ++i) std::this_thread::sleep_for(10ms);
  std::lock_guard<std::mutex> lock(mutex);
  for (const std::string profile : {"health", "recorder/health", "console/health"})
    EXPECT_EQ(nodes_seen[profile].size(), static_cast<std::size_t>(kNodes)) << "reader profile '" << profile << "'";
}

// A sample Fast DDS refuses is reported on its topic as a writer's event; its number stays used,
// so readers see the gap.
TEST(DdsProfile, ARefusedWriteIsAWritersEventOnItsTopic) {
  StreamEventQueue events;
  detail::WriterEventListener listener("health", events.Callback());
  listener.OnWriteRefused(27);
  listener.OnWriteRefused(28);
  const auto raised = events.Drain();
  ASSERT_EQ(raised.size(), 2u);
  for (std::size_t i = 0; i < raised.size(); ++i) {
    EXPECT_EQ(raised[i].kind, StreamEventKind::kWriteRefused);
    EXPECT_EQ(raised[i].topic, "health");
    EXPECT_FALSE(raised[i].on_reader);
    EXPECT_EQ(raised[i].total_count, static_cast<std::int32_t>(i + 1));
    EXPECT_EQ(raised[i].count_change, 1);
  }
  EXPECT_STREQ(ToString(StreamEventKind::kWriteRefused), "write_refused");
}

// A node's sample handler that throws (a tracker's OpenCV assertion, say) does not take the
// process down inside Fast DDS: the node is told to stop, with exit code 1, and the reader
// and its participant still close cleanly.
TEST(DdsProfile, AHandlerThatThrowsStopsTheNodeWithExitCodeOne) {
  RealClock clock;
  ASSERT_FALSE(Shutdown::Requested());
  auto p = Participant::Create(SingleHost(kDomainThrows, "throws"));
  std::atomic<int> calls{0};
  ReaderOptions<idl::PingPubSubType> ro;
  ro.on_sample = [&](const idl::Ping&, const ReceiveInfo&) {
    ++calls;
    throw std::runtime_error("frame 7: ROI outside the image");
  };
  {
    Reader<idl::PingPubSubType> reader(*p, "ping", ro);
    Writer<idl::PingPubSubType> writer(*p, "ping", clock, {"throws.writer", "", {}});
    ASSERT_EQ(MatchedAfterWaiting(reader), 1);
    idl::Ping s;
    ASSERT_NO_FATAL_FAILURE(WritePings(writer, clock, 3, &s));
    for (int i = 0; i < 100 && calls < 3; ++i) std::this_thread::sleep_for(10ms);
    EXPECT_EQ(calls.load(), 3);  // every sample still reached the handler
  }
  EXPECT_TRUE(Shutdown::Requested());
  EXPECT_TRUE(Shutdown::Failed());
  CLI::App app;
  EXPECT_EQ(RunProgram("throws", app, [] { return 0; }), 1);
}

}  // namespace
}  // namespace beatsync::dds
