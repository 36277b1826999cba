// The two carts as two hosts on this machine (deploy/netns/two-carts.sh): samples cross the
// cart link over UDP between two network namespaces, each cart with shared memory of its own;
// the link's faults (loss, a partition) and its return. Skipped, saying why, where this machine
// cannot make network namespaces.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "test_support.hpp"

namespace beatsync {
namespace {

using namespace std::chrono_literals;
using testing::NodeProcess;
using testing::TwoCartLink;

// The ping pair split over the carts: the publisher on the imaging cart, the subscriber on the
// robot cart, each on its cart's participant profile.
constexpr const char* kPingCarts = R"(name: ping-carts
nodes:
  - name: ping-sub
    executable: beatsync-ping
    args: [sub, --set, report_period_s=0.2]
    role: robot-cart
    environment: [BEATSYNC_DDS_PROFILE=robot_cart]
  - name: ping-pub
    executable: beatsync-ping
    args: [pub]
    role: imaging-cart
    environment: [BEATSYNC_DDS_PROFILE=imaging_cart]
    start_delay_s: 0.2
)";

std::string Prefix(const char* test) { return std::string("bs") + test + std::to_string(getpid() % 100000); }

std::vector<std::pair<std::string, std::string>> Env(int domain, const TwoCartLink& link) {
  return {{"BEATSYNC_DOMAIN", std::to_string(domain)}, {"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}, link.Env()};
}

TEST(TwoCarts, PingCrossesTheCartLinkOverUdp) {
  TwoCartLink link(Prefix("p"));
  if (!link.available()) GTEST_SKIP() << link.unavailable_reason();
  // The link's ends exist only inside the namespaces.
  EXPECT_FALSE(std::filesystem::exists("/sys/class/net/cart0")) << "the cart link is in this host's namespace";
  const long before = link.TxPackets("imaging");
  ASSERT_GE(before, 0) << link.Run("stats").second;

  std::vector<std::string> args = {testing::WriteTempFile("ping-carts.yaml", kPingCarts), "--duration", "4"};
  for (const auto& a : link.RoleCommandArgs()) args.push_back(a);
  NodeProcess launch("beatsync-launch", args, Env(175, link));
  auto st = launch.WaitExit(40s);
  ASSERT_TRUE(st.has_value()) << launch.AllOutput();
  EXPECT_TRUE(st->Success()) << st->Describe() << "\n" << launch.AllOutput();

  long published = -1, received = -1;
  for (const auto& l : launch.stdout_lines()) {
    if (auto at = l.find("ping pub: published "); at != std::string::npos) published = std::stol(l.substr(at + 20));
    if (auto at = l.find("ping sub: "); at != std::string::npos && l.find("samples in") != std::string::npos)
      received = std::stol(l.substr(at + 10));
  }
  ASSERT_GT(published, 300) << launch.AllOutput();
  // All but those sent before the two matched (the first announcement crosses in milliseconds).
  EXPECT_GE(received, published - 20) << launch.AllOutput();
  // They crossed the link: each sample is a packet out of the imaging cart (shared memory
  // cannot carry them, each cart has its own).
  const long sent = link.TxPackets("imaging") - before;
  EXPECT_GE(sent, received) << link.Run("stats").second;
}

}  // namespace
}  // namespace beatsync
