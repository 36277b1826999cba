// dds::HandoffWriter over real DDS: the loop that posts never waits on a write. A drill's
// block_writes holds the writer's thread in a write for 2 s (as a Fast DDS write waits on
// a dead process's shared-memory port); the posts made meanwhile return, the oldest beyond the
// queue's capacity dropped, and once the write returns the reader gets the newest, in order.
#include "beatsync/common/dds/handoff_writer.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/fault_injection.hpp"
#include "beatsync/idl/topics.hpp"
#include "test_support.hpp"
#include "dds_test_participant.hpp"

namespace beatsync {
namespace {

using namespace std::chrono_literals;

constexpr int kDomainHandoff = 195;
constexpr int kPostsWhileHeld = 200;
constexpr std::size_t kCapacity = 8;

dds::ParticipantOptions Options(const std::string& name) { return testing::TestParticipantOptions(kDomainHandoff, name); }

template <typename Done>
bool WaitFor(Done done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return done();
}

TEST(HandoffWriter, PostsReturnWhileItsWriteIsHeldAndTheNewestAreWrittenAfter) {
  RealClock clock;
  auto participant = dds::Participant::Create(Options("handoff"));
  std::mutex mutex;
  std::vector<double> received;  // position_m of each robot/state received
  dds::ReaderOptions<idl::RobotStatePubSubType> ro;
  ro.on_sample = [&](const idl::RobotState& s, const dds::ReceiveInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    received.push_back(s.position_m());
  };
  dds::Reader<idl::RobotStatePubSubType> reader(*participant, topics::kRobotState, ro);
  dds::HandoffWriter<idl::RobotStatePubSubType> writer(*participant, topics::kRobotState, clock, {"handoff", "", {}},
                                                       kCapacity);
  ASSERT_TRUE(WaitFor([&] { return writer.matched() > 0; }, 5s)) << "the reader never matched";

  idl::RobotState state;
  state.position_m(-1.0);
  writer.Post(state);
  ASSERT_TRUE(WaitFor([&] { std::lock_guard<std::mutex> lock(mutex); return !received.empty(); }, 5s))
      << "the first post never arrived";

  // From now on every write of robot/state waits until 2 s from now.
  FaultPlan plan;
  FaultStep block;
  block.fault = FaultKind::kBlockWrites;
  block.topic = std::string(topics::kRobotState.name);
  block.at_s = 0.0;
  block.duration_s = 2.0;
  plan.faults.push_back(block);
  InstallNodeFaults(plan, clock.SystemNowNs());
  const std::uint64_t written_before = writer.written();
  state.position_m(0.0);
  writer.Post(state);  // taken by the thread, which is then held in its write
  ASSERT_TRUE(WaitFor([&] { return writer.taken() == 2; }, 1s)) << "the thread never took the second post";
  for (int i = 1; i <= kPostsWhileHeld; ++i) {
    state.position_m(static_cast<double>(i));
    writer.Post(state);
  }
  // Every post returned while the write was held: nothing more was written, and all but the
  // newest kCapacity posts were dropped.
  const std::uint64_t written_during = writer.written();
  const std::uint64_t dropped = writer.dropped();
  ASSERT_TRUE(WaitFor([&] { return writer.written() >= written_before + 1 + kCapacity; }, 5s))
      << "the held write never returned, or the queue was not written after it";
  InstallNodeFaults(FaultPlan{}, clock.SystemNowNs());
  EXPECT_EQ(written_during, written_before) << "a write returned inside the block";
  EXPECT_EQ(dropped, static_cast<std::uint64_t>(kPostsWhileHeld) - kCapacity);
  ASSERT_TRUE(WaitFor([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return !received.empty() && received.back() == static_cast<double>(kPostsWhileHeld);
  }, 5s)) << "the newest post never arrived";
  std::lock_guard<std::mutex> lock(mutex);
  // Received: the first post, the held one, then the newest kCapacity in order.
  ASSERT_EQ(received.size(), 2u + kCapacity);
  EXPECT_EQ(received[1], 0.0);
  for (std::size_t k = 0; k < kCapacity; ++k)
    EXPECT_EQ(received[2 + k], static_cast<double>(kPostsWhileHeld - kCapacity + 1 + k)) << k;
}

}  // namespace
}  // namespace beatsync
