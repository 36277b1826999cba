// DDS-Security on the command path over real DDS, participants in one process with identities
// of a keystore that deploy/security/make-keystore.sh makes for the test. Each test ends with
// zero unauthorised samples accepted: a participant without a certificate, a node without
// permission to write robot/command, a certificate that expired, one that was revoked, and
// permissions a node signed itself are all refused, while the owners of the protected topics
// still talk to each other.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <dlfcn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/dds/security_matching_guard.hpp"
#include "beatsync/common/dds/security_session_keys.hpp"
#include "beatsync/common/dds/writer.hpp"
#include "beatsync/idl/topics.hpp"
#include "test_support.hpp"
#include "dds_test_participant.hpp"

namespace beatsync {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kDomainSecurity = 178;
constexpr int kDomainSecurityStart = 181;  // ten participants started at once

// Runs a shell command; its exit code, output in `out`.
int Shell(const std::string& command, std::string* out = nullptr) {
  std::string full = command + " 2>&1";
  FILE* pipe = popen(full.c_str(), "r");
  if (pipe == nullptr) return -1;
  std::string text;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) text.append(buf, n);
  const int status = pclose(pipe);
  if (out != nullptr) *out = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class Security : public ::testing::Test {
 protected:
  // One keystore for the suite: every node of the manifests, plus the test's strangers.
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("beatsync-security-test-" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    keystore_ = (root_ / "keystore").string();
    const std::string script = testing::SourceDir() + "/deploy/security/make-keystore.sh";
    std::string out;
    ASSERT_EQ(Shell(script + " init " + keystore_, &out), 0) << out;
    ASSERT_EQ(Shell(script + " node " + keystore_ + " expired-controller --publish robot/command --expired", &out), 0)
        << out;
    ASSERT_EQ(Shell(script + " node " + keystore_ + " revoked-controller --publish robot/command", &out), 0) << out;
    // The revoked node's own copy of the keystore from before the revocation: it still
    // believes in itself; every other node reads the new revocation list.
    stale_ = (root_ / "stale").string();
    fs::copy(keystore_, stale_, fs::copy_options::recursive);
    // (under a name of its own: one process holds one profile per identity)
    ASSERT_EQ(Shell("cd " + stale_ + "/nodes && mv revoked-controller stale-controller && sed -i -e 's|" + keystore_ +
                    "|" + stale_ + "|g' -e 's|revoked-controller|stale-controller|g' stale-controller/security.xml"),
              0);
    ASSERT_EQ(Shell(script + " revoke " + keystore_ + " revoked-controller", &out), 0) << out;
    // A node that signs its own permissions (allowing robot/command) with its identity key:
    // the permissions CA is another authority, so this signature is worth nothing.
    ASSERT_EQ(Shell(script + " node " + keystore_ + " forger --publish us/poi", &out), 0) << out;
    const std::string forger_dir = keystore_ + "/nodes/forger";
    ASSERT_EQ(Shell("sed -i 's|<topic>us/poi</topic>|<topic>robot/command</topic>|' " + forger_dir +
                        "/permissions.xml && openssl smime -sign -text -in " + forger_dir + "/permissions.xml -out " +
                        forger_dir + "/permissions.p7s -signer " + forger_dir + "/cert.pem -inkey " + forger_dir +
                        "/key.pem",
                    &out),
              0)
        << out;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static dds::ParticipantOptions Options(const std::string& identity, const std::string& keystore = keystore_) {
    dds::ParticipantOptions o = testing::TestParticipantOptions(kDomainSecurity, identity);
    o.security_dir = keystore;
    return o;
  }

  // The robot's side: a secure reader of robot/command that counts samples by source.
  struct Robot {
    explicit Robot(const std::string& keystore = keystore_)
        : participant(dds::Participant::Create(Options("robot", keystore))),
          reader(*participant, topics::kRobotCommand,
                 dds::ReaderOptions<idl::RobotCommandPubSubType>{
                     "", [this](const idl::RobotCommand& c, const dds::ReceiveInfo&) {
                       if (c.header().source_id() == "controller-primary")
                         ++from_controller;
                       else
                         ++from_others;
                     }, {}}) {}
    std::unique_ptr<dds::Participant> participant;
    std::atomic<int> from_controller{0};
    std::atomic<int> from_others{0};
    dds::Reader<idl::RobotCommandPubSubType> reader;
  };

  // Writes robot/command at 100 Hz from `writer` for `duration`.
  static void WriteCommands(dds::Writer<idl::RobotCommandPubSubType>& writer, std::chrono::milliseconds duration) {
    const auto end = Clock::now() + duration;
    idl::RobotCommand c;
    c.current_a(0.5);
    c.law("intrusion");
    while (Clock::now() < end) {
      writer.Write(c);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  // Waits until `done` or the timeout; true if done.
  static bool WaitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (!done()) {
      if (Clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }

  // The robot with the primary controller matched and delivering: the baseline the refusals
  // are measured against (a refusal on a link that carries nothing would prove nothing).
  void StartAuthorisedPair() {
    robot_ = std::make_unique<Robot>();
    controller_p_ = dds::Participant::Create(Options("controller-primary"));
    controller_ = std::make_unique<dds::Writer<idl::RobotCommandPubSubType>>(
        *controller_p_, topics::kRobotCommand, clock_,
        dds::WriterOptions{"controller-primary", topics::kRobotCommandPrimaryProfile, {}});
    ASSERT_TRUE(WaitFor([&] { return robot_->reader.matched() >= 1; }, std::chrono::seconds(15)))
        << "the secure robot and controller never matched";
    WriteCommands(*controller_, std::chrono::milliseconds(300));
    ASSERT_TRUE(WaitFor([&] { return robot_->from_controller.load() > 0; }, std::chrono::seconds(5)))
        << "the secure controller's commands never reached the robot";
  }

  static fs::path root_;
  static std::string keystore_;
  static std::string stale_;
  RealClock clock_;
  std::unique_ptr<Robot> robot_;
  std::unique_ptr<dds::Participant> controller_p_;
  std::unique_ptr<dds::Writer<idl::RobotCommandPubSubType>> controller_;
};

fs::path Security::root_;
std::string Security::keystore_;
std::string Security::stale_;

TEST_F(Security, TheOwnersOfTheProtectedTopicsTalkOverEncryptedMessages) {
  StartAuthorisedPair();
  EXPECT_EQ(robot_->from_others.load(), 0);
  EXPECT_TRUE(robot_->participant->secure());
  // The governance: only authenticated participants, every message encrypted, access control
  // on robot/command, safety/mode and surgeon/command (and every other topic).
  std::ifstream governance(keystore_ + "/governance.xml");
  std::stringstream text;
  text << governance.rdbuf();
  for (const char* topic : {"robot/command", "safety/mode", "surgeon/command"})
    EXPECT_NE(text.str().find(std::string("<topic_expression>") + topic +
                              "</topic_expression>\n          <enable_discovery_protection>true"),
              std::string::npos)
        << topic;
  EXPECT_NE(text.str().find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(text.str().find("<rtps_protection_kind>ENCRYPT"), std::string::npos);
  EXPECT_NE(text.str().find("<enable_write_access_control>true"), std::string::npos);
}

// Fast DDS 2.9.1 matched a discovered participant's authentication endpoints through one shared
// proxy object, with no lock: two participants discovered at once on two receive threads lost
// one of the two matches, and that pair never authenticated (the system then ran with streams
// that never flowed). The guard (security_matching_guard.hpp) serialises those calls. Ten
// participants started at once, the whole system's worth, must each authenticate all nine
// others, every round.
TEST_F(Security, TenParticipantsStartedAtOnceAllAuthenticateEachOther) {
  const dds::SecurityMatchingGuardStatus before = dds::SecurityMatchingGuard();
  ASSERT_TRUE(before.installed) << before.problem;
  const std::vector<std::string> identities = {"simulator",          "imaging",           "ecg-detector",
                                               "motion-predictor",   "controller-primary", "controller-backup",
                                               "haptic-master",      "robot",             "safety-monitor",
                                               "recorder"};
  const int others = static_cast<int>(identities.size()) - 1;
  for (int round = 1; round <= 3; ++round) {
    // Made, authenticated and deleted within 2 minutes, or the stacks show where it waits.
    const testing::HangWatch watch("round " + std::to_string(round), std::chrono::minutes(2));
    std::vector<std::unique_ptr<dds::Participant>> participants(identities.size());
    std::vector<std::thread> starts;
    for (std::size_t i = 0; i < identities.size(); ++i)
      starts.emplace_back([&, i] {
        dds::ParticipantOptions o = Options(identities[i]);
        o.domain = kDomainSecurityStart;
        participants[i] = dds::Participant::Create(o);
      });
    for (auto& t : starts) t.join();
    const bool all = WaitFor(
        [&] {
          for (const auto& p : participants)
            if (p->authenticated_participants() < others) return false;
          return true;
        },
        std::chrono::seconds(30));
    std::string counts;
    for (std::size_t i = 0; i < identities.size(); ++i)
      counts += " " + identities[i] + "=" + std::to_string(participants[i]->authenticated_participants());
    EXPECT_TRUE(all) << "round " << round << ": authenticated others (of " << others << ") after 30 s:" << counts;
    for (const auto& p : participants) EXPECT_EQ(p->security_events(), 0) << "round " << round;
  }
  // The library's calls went through the guard: one match per discovered participant at least.
  const dds::SecurityMatchingGuardStatus after = dds::SecurityMatchingGuard();
  EXPECT_GE(after.builtin_calls - before.builtin_calls, 3u * identities.size() * others);
  EXPECT_GE(after.key_exchange_calls - before.key_exchange_calls, 3u * identities.size() * others);
}

// Fast DDS 2.9.1 derives the session key of every message it decodes; the memo
// (security_session_keys.hpp) derives it once per session. Its keys must be the library's own,
// for both labels and both key lengths, and the secure pair must talk through it.
TEST_F(Security, SessionKeysAreTheLibrarysOwnAndDerivedOncePerSession) {
  const dds::SecuritySessionKeysStatus before = dds::SecuritySessionKeys();
  ASSERT_TRUE(before.installed) << before.problem;
  if (!before.enabled) GTEST_SKIP() << "BEATSYNC_SESSION_KEY_MEMO=off in the test's environment";
  constexpr const char* kSymbol = BEATSYNC_COMPUTE_SESSIONKEY_SYMBOL;
  using Key = std::array<std::uint8_t, 32>;
  using Derive = void (*)(void*, Key*, bool, const Key*, const Key*, std::uint32_t, int);
  const auto library = reinterpret_cast<Derive>(dlsym(RTLD_NEXT, kSymbol));
  const auto bound = reinterpret_cast<Derive>(dlsym(RTLD_DEFAULT, kSymbol));
  ASSERT_NE(library, nullptr);
  ASSERT_NE(bound, library) << "the library's calls would not reach the memo";
  alignas(64) unsigned char transform[256] = {};  // the derivation reads no member of it
  Key master_key{}, master_salt{};
  for (std::size_t i = 0; i < 32; ++i) {
    master_key[i] = static_cast<std::uint8_t>(0x30 + i);
    master_salt[i] = static_cast<std::uint8_t>(0xa0 ^ i);
  }
  std::vector<Key> seen;
  for (bool receiver_specific : {false, true})
    for (int length : {16, 32})
      for (std::uint32_t session : {1u, 2u, 0x01020304u}) {
        Key expected{}, first{}, again{};
        library(transform, &expected, receiver_specific, &master_key, &master_salt, session, length);
        const dds::SecuritySessionKeysStatus s0 = dds::SecuritySessionKeys();
        bound(transform, &first, receiver_specific, &master_key, &master_salt, session, length);
        bound(transform, &again, receiver_specific, &master_key, &master_salt, session, length);
        const dds::SecuritySessionKeysStatus s1 = dds::SecuritySessionKeys();
        const std::string what = std::string(receiver_specific ? "SessionReceiverKey" : "SessionKey") + ", " +
                                 std::to_string(length) + " bytes, session " + std::to_string(session);
        EXPECT_EQ(first, expected) << what;
        EXPECT_EQ(again, expected) << what;
        EXPECT_EQ(s1.derived - s0.derived, 1u) << what;
        EXPECT_EQ(s1.reused - s0.reused, 1u) << what;
        for (const Key& k : seen) EXPECT_NE(k, expected) << what << ": the same key as another derivation";
        seen.push_back(expected);
      }
  // The secure robot and controller: their messages decode with the memo's keys, and a key is
  // derived far less often than it is used.
  const dds::SecuritySessionKeysStatus start = dds::SecuritySessionKeys();
  StartAuthorisedPair();
  WriteCommands(*controller_, std::chrono::milliseconds(1000));
  const dds::SecuritySessionKeysStatus end = dds::SecuritySessionKeys();
  EXPECT_GT(robot_->from_controller.load(), 50);
  EXPECT_EQ(robot_->from_others.load(), 0);
  EXPECT_GT(end.reused - start.reused, 4 * (end.derived - start.derived))
      << "derived " << end.derived - start.derived << ", reused " << end.reused - start.reused;
}

TEST_F(Security, ASessionKeyMemoSettingOtherThanOnOrOffIsAClearError) {
  const char* kept = std::getenv("BEATSYNC_SESSION_KEY_MEMO");
  const std::string saved = kept != nullptr ? kept : "";
  setenv("BEATSYNC_SESSION_KEY_MEMO", "maybe", 1);
  EXPECT_EQ(dds::SessionKeyMemoSettingError(), "BEATSYNC_SESSION_KEY_MEMO: 'maybe' is neither on nor off");
  try {
    dds::Participant::Create(Options("robot"));
    ADD_FAILURE() << "a secure participant was created with BEATSYNC_SESSION_KEY_MEMO=maybe";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("'maybe' is neither on nor off"), std::string::npos) << e.what();
  }
  for (const char* ok : {"on", "off"}) {
    setenv("BEATSYNC_SESSION_KEY_MEMO", ok, 1);
    EXPECT_EQ(dds::SessionKeyMemoSettingError(), "") << ok;
  }
  if (kept != nullptr)
    setenv("BEATSYNC_SESSION_KEY_MEMO", saved.c_str(), 1);
  else
    unsetenv("BEATSYNC_SESSION_KEY_MEMO");
}

TEST_F(Security, AParticipantWithoutCertificateCannotDiscoverReadOrWriteAProtectedTopic) {
  StartAuthorisedPair();
  // The strangers: open participants of the same domain and transports, one writing
  // robot/command, one reading the three protected topics (they see each other; what counts is
  // what they get from the system's nodes).
  dds::ParticipantOptions open = Options("intruder");
  open.security_dir.clear();
  auto stranger = dds::Participant::Create(open);
  open.name = "eavesdropper";
  auto eavesdropper = dds::Participant::Create(open);
  dds::Writer<idl::RobotCommandPubSubType> command(*stranger, topics::kRobotCommand, clock_,
                                                   dds::WriterOptions{"intruder", topics::kRobotCommandPrimaryProfile, {}});
  std::atomic<int> read{0};
  auto count = [&read](const auto& sample, const dds::ReceiveInfo&) {
    if (sample.header().source_id() != "intruder") ++read;
  };
  dds::Reader<idl::RobotCommandPubSubType> commands(*eavesdropper, topics::kRobotCommand, {"", count, {}});
  dds::Reader<idl::SafetyModePubSubType> modes(*eavesdropper, topics::kSafetyMode, {"", count, {}});
  dds::Reader<idl::SurgeonCommandPubSubType> surgeon(*eavesdropper, topics::kSurgeonCommand, {"", count, {}});
  // Meanwhile the system's owners write all three protected topics.
  auto monitor_p = dds::Participant::Create(Options("safety-monitor"));
  dds::Writer<idl::SafetyModePubSubType> mode(*monitor_p, topics::kSafetyMode, clock_, {"safety-monitor", "", {}});
  auto haptic_p = dds::Participant::Create(Options("haptic-master"));
  dds::Writer<idl::SurgeonCommandPubSubType> surgeon_w(*haptic_p, topics::kSurgeonCommand, clock_, {"haptic-master", "", {}});
  const auto end = Clock::now() + std::chrono::seconds(4);
  idl::SafetyMode m;
  idl::SurgeonCommand s;
  idl::RobotCommand c;
  while (Clock::now() < end) {
    mode.Write(m);
    surgeon_w.Write(s);
    controller_->Write(c);
    command.Write(c);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(robot_->from_others.load(), 0) << "unauthorised samples accepted by the robot";
  EXPECT_EQ(read.load(), 0) << "protected samples of the system's nodes the eavesdropper read";
  EXPECT_EQ(command.matched(), 1) << "the stranger's writer discovered a reader besides the eavesdropper's";
  EXPECT_EQ(commands.matched(), 1) << "the eavesdropper's robot/command reader discovered a writer besides the stranger's";
  EXPECT_EQ(modes.matched() + surgeon.matched(), 0) << "the eavesdropper discovered a writer of safety/mode or surgeon/command";
  EXPECT_GE(robot_->participant->security_events(), 2) << "the robot's participant reported no refused authentication";
  EXPECT_EQ(robot_->reader.matched(), 1) << "the robot's reader matched more than the controller";
  EXPECT_GT(robot_->from_controller.load(), 100) << "the controller's commands stopped meanwhile";
}

TEST_F(Security, ANodeWithoutWritePermissionIsRefusedRobotCommand) {
  StartAuthorisedPair();
  auto imaging = dds::Participant::Create(Options("imaging"));
  // Its own participant refuses to make the writer: imaging's permissions publish us/poi only.
  EXPECT_THROW((dds::Writer<idl::RobotCommandPubSubType>(*imaging, topics::kRobotCommand, clock_,
                                                         dds::WriterOptions{"imaging", topics::kRobotCommandPrimaryProfile, {}})),
               dds::DdsError);
  // What it may write still flows.
  dds::Writer<idl::PoiMeasurementPubSubType> poi(*imaging, topics::kUsPoi, clock_, {"imaging", "", {}});
  std::atomic<int> poi_read{0};
  dds::Reader<idl::PoiMeasurementPubSubType> poi_reader(
      *robot_->participant, topics::kUsPoi, {"", [&](const auto&, const dds::ReceiveInfo&) { ++poi_read; }, {}});
  EXPECT_TRUE(WaitFor([&] {
    idl::PoiMeasurement p;
    poi.Write(p);
    return poi_read.load() > 0;
  }, std::chrono::seconds(10))) << "imaging's permitted us/poi never arrived";
  EXPECT_EQ(robot_->from_others.load(), 0) << "unauthorised samples accepted by the robot";
}

TEST_F(Security, PermissionsANodeSignedItselfAreRefused) {
  // The forger's identity is valid, its permissions signed by its own key: its participant is
  // not made, so it never reaches the domain.
  EXPECT_THROW(dds::Participant::Create(Options("forger")), dds::DdsError);
}

// A participant with an expired or revoked certificate: refused when it is made, or, made with
// a view of its own that still trusts it, never matched by the system's nodes.
class RefusedIdentity : public Security, public ::testing::WithParamInterface<std::pair<const char*, bool>> {};

TEST_P(RefusedIdentity, IsRefusedAndNoneOfItsCommandsIsAccepted) {
  const auto [identity, stale_view] = GetParam();
  StartAuthorisedPair();
  std::unique_ptr<dds::Participant> refused;
  try {
    refused = dds::Participant::Create(Options(identity, stale_view ? stale_ : keystore_));
  } catch (const dds::DdsError& e) {
    SUCCEED() << identity << " refused at creation: " << e.what();
  }
  if (refused != nullptr) {
    const int events_before = robot_->participant->security_events();
    dds::Writer<idl::RobotCommandPubSubType> command(*refused, topics::kRobotCommand, clock_,
                                                     dds::WriterOptions{identity, topics::kRobotCommandPrimaryProfile, {}});
    WriteCommands(command, std::chrono::seconds(4));
    EXPECT_EQ(command.matched(), 0) << identity << "'s writer matched the robot";
    EXPECT_GT(robot_->participant->security_events(), events_before)
        << "the robot's participant reported no refused authentication of " << identity;
  }
  EXPECT_EQ(robot_->from_others.load(), 0) << "unauthorised samples accepted by the robot";
  EXPECT_EQ(robot_->reader.matched(), 1);
}

INSTANTIATE_TEST_SUITE_P(ExpiredOrRevoked, RefusedIdentity,
                         ::testing::Values(std::make_pair("expired-controller", false),
                                           std::make_pair("revoked-controller", false),
                                           std::make_pair("stale-controller", true)),
                         [](const auto& info) {
                           return std::string(info.param.first == std::string("expired-controller") ? "Expired"
                                                                                                    : "Revoked") +
                                  (info.param.second ? "ItsOwnRevocationListStale" : "");
                         });

TEST_F(Security, AKeystoreWithoutTheNodesIdentityIsAClearError) {
  try {
    dds::Participant::Create(Options("no-such-node"));
    FAIL() << "made a participant without an identity";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("no identity 'no-such-node'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace beatsync
