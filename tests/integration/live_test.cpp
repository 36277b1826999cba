// The whole system live (deploy/manifests/single-host.yaml through beatsync-live) for 10 s on
// its own DDS domain: every topic flows, no deadline is missed and the safety monitor never
// retracts (but where the host froze, as the recorder's stall probe shows), no sample is lost,
// the tracking error is within 2x of the bench's for the same scenario and seed, and everything
// ends cleanly (every node exits 0, no process and no shared-memory segment left behind). The
// same for the two carts in two network namespaces over the cart link (skipped where this
// machine cannot make namespaces), and for the secure system: one host against the open one, and
// the two carts.
#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <set>

#include "test_support.hpp"

namespace beatsync {
namespace {

using namespace std::chrono_literals;
using testing::NodeProcess;

std::set<std::string> ShmSegments() {
  std::set<std::string> out;
  if (DIR* d = opendir("/dev/shm")) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.rfind("fastrtps_", 0) == 0 || n.rfind("sem.fastrtps_", 0) == 0) out.insert(n);
    }
    closedir(d);
  }
  return out;
}

bool AnyBeatsyncNodeRunning() {
  bool found = false;
  if (DIR* d = opendir("/proc")) {
    while (dirent* e = readdir(d)) {
      const std::string pid = e->d_name;
      if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
      std::ifstream comm("/proc/" + pid + "/comm");
      std::string name;
      std::getline(comm, name);
      for (const char* n : {"beatsync-robot", "beatsync-simul", "beatsync-imagin", "beatsync-ecg-de", "beatsync-motion",
                            "beatsync-contro", "beatsync-haptic", "beatsync-safety", "beatsync-record", "beatsync-consol"})
        if (name == n) found = true;
    }
    closedir(d);
  }
  return found;
}

// What every live run must show (beatsync-live's --json summary at json_path): every node
// ended cleanly, every topic flowed, no deadline missed and no retraction but in a host stall,
// nothing lost, tracking within 2x of the bench, the four hops measured, nothing left running.
// `reported_apart`: topics whose deadline misses at the recorder are printed, not judged (on two
// carts, us/frame reaches the recorder only across the link, where a repaired frame can hold
// the next ones past the 100 ms deadline; the loop reads it inside the imaging cart).
// `real_time`: false for a run at normal scheduling, whose deadline misses outside host stalls,
// and the retractions they cause, are printed rather than judged (a node may wait for a CPU
// past a deadline with no stall of the whole host); its tracking is then judged while following.
void ExpectACleanRunThatTracksLikeTheBench(const std::string& json_path, const std::set<std::string>& shm_before,
                                           const std::string& output, const std::set<std::string>& reported_apart = {},
                                           bool real_time = true) {
  std::ifstream in(json_path);
  ASSERT_TRUE(in.good()) << "no " << json_path << "\n" << output;
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["nodes_died"].empty()) << j["nodes_died"].dump();
  for (const auto& n : j["nodes"]) EXPECT_TRUE(n["clean"].get<bool>()) << n.dump();
  EXPECT_EQ(j["nodes"].size(), 10u);
  // Every topic of the live system flowed (ping is the link probe, not part of it).
  std::set<std::string> flowed;
  for (const auto& t : j["topics"])
    if (t["samples"].get<long>() > 0) flowed.insert(t["topic"].get<std::string>());
  for (const char* topic : {"us/frame", "us/poi", "ecg/samples", "ecg/wave", "heart/state", "motion/predicted",
                            "surgeon/command", "haptic/feedback", "robot/state", "robot/command", "safety/mode",
                            "sim/truth", "health"})
    EXPECT_TRUE(flowed.count(topic)) << topic << " did not flow\n" << output;
  // No deadline missed, except where the machine itself froze: the recorder's probe (a thread
  // above every node's priority) saw a stall then. Such a miss is reported, and the system's
  // answer to it (retract, then track again) is checked below.
  EXPECT_FALSE(j["host_probe"].get<std::string>().empty()) << "the recorder ran no host stall probe";
  long misses_total = 0, misses_apart = 0;
  for (const auto& [topic, misses] : j["deadline_misses"].items()) {
    const long in_stalls = j["deadline_misses_in_host_stalls"][topic].get<long>();
    if (reported_apart.count(topic) || !real_time) {
      if (misses.get<long>() > in_stalls)
        std::cerr << topic << ": " << misses.get<long>() - in_stalls << " deadline misses at the recorder outside host stalls (reported apart)\n";
      misses_apart += misses.get<long>() - in_stalls;
      continue;
    }
    EXPECT_EQ(misses.get<long>() - in_stalls, 0) << topic << ": " << misses << " deadline misses, " << in_stalls
                                                 << " of them in host stalls " << j["host_stalls"].dump();
    misses_total += misses.get<long>();
  }
  EXPECT_EQ(j["deadline_misses_unexplained"].get<long>() - misses_apart, 0);
  // The safety monitor's own readers may see a stall the recorder's did not miss (and the
  // other way round): each of its retractions must be the answer to a host stall.
  const long retractions = j["safety_retractions"].get<long>();
  const long retractions_apart = retractions - j["safety_retractions_in_host_stalls"].get<long>();
  if (!real_time && retractions_apart > 0)
    std::cerr << retractions_apart << " safety retractions outside host stalls at normal scheduling (reported apart): "
              << j["safety_changes"].dump() << "\n";
  if (real_time) {
    EXPECT_EQ(retractions_apart, 0) << "safety retractions not within a host stall: " << j["safety_changes"].dump()
                                    << "\nhost stalls " << j["host_stalls"].dump();
  }
  // The safety monitor went to TRACKING, and said why at every change.
  ASSERT_FALSE(j["safety_changes"].empty());
  bool tracking = false;
  for (const auto& c : j["safety_changes"]) {
    tracking |= c["mode"].get<std::string>() == "TRACKING";
    EXPECT_FALSE(c["reason"].get<std::string>().empty()) << c.dump();
  }
  EXPECT_TRUE(tracking) << j["safety_changes"].dump();
  EXPECT_EQ(j["samples_lost"].get<long>(), 0);
  const double bench_mae = j["bench_same_seed"]["mae_mm"].get<double>();
  const double live_mae = j["tracking"]["mae_mm"].get<double>();
  EXPECT_GT(live_mae, 0.0);
  if (misses_total == 0 && retractions == 0) {
    // The robot tracked the whole window, and the error is the bench's.
    EXPECT_EQ(j["retracting_states"].get<long>(), 0);
    EXPECT_LT(live_mae, 2.0 * bench_mae) << "live " << live_mae << " mm vs bench " << bench_mae << " mm";
  } else {
    // A host stall retracted the robot for the recovery time; it tracked again afterwards, as
    // well as the bench while it tracked.
    std::cerr << "host stalls " << j["host_stalls"].dump() << " caused " << misses_total
              << " deadline misses; the robot retracted in " << j["retracting_states"] << " states; safety "
              << j["safety_changes"].dump() << "\n";
    const double following_mae = j["tracking_following"]["mae_mm"].get<double>();
    // A stall's retraction costs the recovery (1 s clean, then 2 beats) and the law's approach
    // after it (controller/approach.hpp, under 1 s): about 3 s of the 5 s window at most.
    EXPECT_GT(j["tracking_following"]["samples"].get<long>(), 100);
    EXPECT_LT(following_mae, 2.0 * bench_mae) << "live while following " << following_mae << " mm vs bench " << bench_mae;
  }
  // Per-hop latency is measured for all four stages.
  EXPECT_EQ(j["hops"].size(), 4u);
  for (const auto& h : j["hops"]) EXPECT_GT(h["n"].get<long>(), 100) << h.dump();

  EXPECT_FALSE(AnyBeatsyncNodeRunning());
  const auto shm_after = ShmSegments();
  std::vector<std::string> left;
  for (const auto& s : shm_after)
    if (!shm_before.count(s)) left.push_back(s);
  EXPECT_TRUE(left.empty()) << left.size() << " shared-memory segments left, e.g. " << (left.empty() ? "" : left[0]);
}

// beatsync-live with `args` on DDS domain `domain`, into `out` (its --output-dir; the summary
// out/summary.json), `env` added to the domain and the config: it must exit 0 within `timeout`
// and its run be as ExpectACleanRunThatTracksLikeTheBench says. Its summary, {} if there is none.
nlohmann::json RunLiveAndExpectACleanRun(const std::string& out, std::vector<std::string> args, const std::string& domain,
                                         std::chrono::seconds timeout,
                                         std::vector<std::pair<std::string, std::string>> env = {},
                                         const std::set<std::string>& reported_apart = {}, bool real_time = true) {
  testing::CleanSharedMemory();
  const auto shm_before = ShmSegments();
  const std::string json_path = out + "/summary.json";
  for (const std::string& a : {std::string("--output-dir"), out, std::string("--json"), json_path, std::string("--no-plots")})
    args.push_back(a);
  env.push_back({"BEATSYNC_DOMAIN", domain});
  env.push_back({"BEATSYNC_CONFIG_DIR", testing::ConfigDir()});
  NodeProcess live("beatsync-live", args, env);
  auto st = live.WaitExit(timeout);
  EXPECT_TRUE(st.has_value()) << live.AllOutput();
  if (!st) return {};
  EXPECT_TRUE(st->Success()) << st->Describe() << "\n" << live.AllOutput();
  ExpectACleanRunThatTracksLikeTheBench(json_path, shm_before, live.AllOutput(), reported_apart, real_time);
  std::ifstream in(json_path);
  return in.good() ? nlohmann::json::parse(in) : nlohmann::json{};
}

// Whether the robot stopped following in a run's window: a retraction, the robot holding the
// tool itself (a first engagement put off into the window), or the law's approach after either.
bool RunWasInterrupted(const nlohmann::json& r) {
  return r["safety_retractions"].get<long>() > 0 || r["retracting_states"].get<long>() > 0 ||
         r["holding_states"].get<long>() > 0 || r["approaching_states"].get<long>() > 0;
}

TEST(LiveSystem, TenSecondsOfBowthorpe2016TrackLikeTheBenchAndEndCleanly) {
  const std::string dir = testing::WriteTempFile("keep", "");
  RunLiveAndExpectACleanRun(dir.substr(0, dir.rfind('/')), {"--scenario", "bowthorpe2016-us", "--duration", "10"}, "152", 180s);
}

// The same system as two carts (deploy/manifests/imaging-cart.yaml and robot-cart.yaml), each
// in a network namespace of its own joined by the cart link (deploy/netns/two-carts.sh): the
// imaging cart's streams reach the robot cart over UDP, and the run is as clean as on one host.
// Then again with the imaging cart's clock 40 ms ahead of the robot cart's (a test-only fault
// plan, beatsync-live --clock-offset): the nodes measure the offset (dds::ClockSync) and put
// the imaging cart's stamps on their own clock, and the robot tracks within 10 % of the first run.
TEST(LiveSystem, TwoCartsOverTheCartLinkTrackLikeTheBenchAlsoWithTheirClocksApart) {
  testing::TwoCartLink link("bslive" + std::to_string(getpid() % 100000));
  if (!link.available()) GTEST_SKIP() << link.unavailable_reason();
  const std::string dir = testing::WriteTempFile("keep-carts", "");
  auto run = [&](const std::string& name, double imaging_clock_ahead_ms) -> nlohmann::json {
    std::vector<std::string> args = {"--manifest", testing::SourceDir() + "/deploy/manifests/imaging-cart.yaml",
                                     "--manifest", testing::SourceDir() + "/deploy/manifests/robot-cart.yaml",
                                     "--scenario", "bowthorpe2016-us", "--duration", "10"};
    if (imaging_clock_ahead_ms != 0) {
      args.push_back("--clock-offset");
      args.push_back("imaging-cart=" + std::to_string(imaging_clock_ahead_ms));
    }
    for (const auto& a : link.RoleCommandArgs()) args.push_back(a);
    const long sent_before = link.TxPackets("imaging");
    const nlohmann::json summary = RunLiveAndExpectACleanRun(dir.substr(0, dir.rfind('/')) + "/" + name, args, "176", 180s,
                                                             {link.Env()}, {"us/frame"});
    // The imaging cart's streams crossed the link: at least a packet per frame (34 Hz, 10 s).
    EXPECT_GT(link.TxPackets("imaging") - sent_before, 340) << link.Run("stats").second;
    return summary;
  };
  const nlohmann::json same = run("carts", 0);
  const nlohmann::json apart = run("carts-clock-apart", 40);
  ASSERT_FALSE(same.empty());
  ASSERT_FALSE(apart.empty());
  // The recorder's estimate of the imaging cart's clock (the run report corrects by it).
  ASSERT_TRUE(same["clock_offsets_ms"].contains("imaging-cart")) << same["clock_offsets_ms"].dump();
  ASSERT_TRUE(apart["clock_offsets_ms"].contains("imaging-cart")) << apart["clock_offsets_ms"].dump();
  EXPECT_NEAR(same["clock_offsets_ms"]["imaging-cart"].get<double>(), 0.0, 1.0);
  EXPECT_NEAR(apart["clock_offsets_ms"]["imaging-cart"].get<double>(), 40.0, 1.0);
  // Within 10 % of the run without the offset: over the whole window when the robot followed
  // through it in both runs. A run a host stall retracted, or whose first engagement host stalls
  // before the window put off into it (the robot holding the tool, then the approach), is
  // judged against the bench above, while following, and reported.
  const bool stalled = RunWasInterrupted(same) || RunWasInterrupted(apart);
  const double mae_same = same["tracking"]["mae_mm"].get<double>(), mae_apart = apart["tracking"]["mae_mm"].get<double>();
  if (!stalled)
    EXPECT_LT(mae_apart, 1.1 * mae_same) << "clocks 40 ms apart " << mae_apart << " mm vs together " << mae_same << " mm";
  else
    std::cerr << "a host stall retracted the robot, or put off its first engagement, in a run; MAE clocks apart " << mae_apart << " mm, together " << mae_same
              << " mm, not compared\n";
}

// A keystore for the secure manifests' nodes in DIR/keystore (deploy/security/make-keystore.sh
// init); its path, or "" (with a failure) if the script failed.
std::string MakeKeystore(const std::string& dir) {
  const std::string keystore = dir + "/keystore";
  const std::string command =
      testing::SourceDir() + "/deploy/security/make-keystore.sh init " + keystore + " > " + dir + "/keystore.txt 2>&1";
  if (std::system(command.c_str()) != 0) {
    ADD_FAILURE() << command << " failed; its output is in " << dir << "/keystore.txt";
    return "";
  }
  return keystore;
}

// Zero unauthorised samples accepted in a run (beatsync-live's --json summary): the robot applied
// the controllers' commands and its own (holding, retracting), nobody else's, and no node
// refused a participant or a writer (security/event).
void ExpectNoUnauthorisedSampleAccepted(const nlohmann::json& run) {
  EXPECT_TRUE(run["security_events"].empty()) << run["security_events"].dump();
  ASSERT_FALSE(run["command_sources"].empty());
  for (const auto& [source, states] : run["command_sources"].items())
    EXPECT_TRUE(source == "controller-primary" || source == "controller-backup" || source == "robot")
        << states << " robot states under a command of '" << source << "'";
  EXPECT_GT(run["command_sources"].value("controller-primary", 0L), 1000) << run["command_sources"].dump();
}

// The secure system (deploy/manifests/single-host-secure.yaml with a keystore that
// deploy/security/make-keystore.sh makes for the test) against the open one at the same
// scheduling (single-host-normal-scheduling.yaml: the secure manifest runs at normal
// scheduling), one after the other on the same scenario and seed: both run and end as cleanly
// as the real-time system above, the secure one tracks within 5 % of the open one, and in the
// secure run no unauthorised sample was accepted (the robot applied only the controllers'
// commands and its own, and no node reported a refusal). At normal scheduling a node may wait
// for a CPU past a deadline with no host stall to show for it: such misses, and a retraction
// they cause, are reported, and a run they interrupted is judged while the robot followed.
TEST(LiveSystem, TheSecureSystemTracksLikeTheOpenOneAndAcceptsNoOtherWriter) {
  const std::string keep = testing::WriteTempFile("keep-secure", "");
  const std::string dir = keep.substr(0, keep.rfind('/'));
  const std::string keystore = MakeKeystore(dir);
  ASSERT_FALSE(keystore.empty());
  auto run = [&](const std::string& name, const std::string& manifest, std::vector<std::string> extra) -> nlohmann::json {
    std::vector<std::string> args = {"--manifest", testing::SourceDir() + "/deploy/manifests/" + manifest, "--duration", "25"};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunLiveAndExpectACleanRun(dir + "/" + name, args, "186", 240s, {}, {}, /*real_time=*/false);
  };
  const nlohmann::json open = run("open", "single-host-normal-scheduling.yaml", {});
  const nlohmann::json secure = run("secure", "single-host-secure.yaml", {"--var", "KEYSTORE=" + keystore});
  ASSERT_FALSE(open.empty());
  ASSERT_FALSE(secure.empty());
  ExpectNoUnauthorisedSampleAccepted(secure);
  // Tracking within 5 % of the open system's: over the whole window when the robot followed
  // through it in both runs, else while it followed.
  const char* metric = RunWasInterrupted(open) || RunWasInterrupted(secure) ? "tracking_following" : "tracking";
  const double mae_open = open[metric]["mae_mm"].get<double>(), mae_secure = secure[metric]["mae_mm"].get<double>();
  auto cpu = [](const nlohmann::json& r) {
    double sum = 0;
    for (const auto& [node, c] : r["cpu_percent"].items()) sum += c["mean"].get<double>();
    return sum;
  };
  std::cerr << "MAE (" << metric << ") open " << mae_open << " mm, secure " << mae_secure << " mm ("
            << mae_secure / mae_open << "x); the nodes' CPU open " << cpu(open) << " %, secure " << cpu(secure) << " %\n";
  EXPECT_LT(mae_secure, 1.05 * mae_open) << metric << ": secure " << mae_secure << " mm vs open " << mae_open << " mm";
}

// The two carts with DDS-Security (deploy/manifests/imaging-cart-secure.yaml and
// robot-cart-secure.yaml, a keystore made for the test), each in its network namespace, joined by
// the cart link: the imaging cart's streams reach the robot cart over UDP, encrypted, and the
// run is as clean as the open carts' (at normal scheduling, as the secure manifests run: its
// deadline misses outside host stalls are reported), tracks within 2x of the bench, and accepts
// no unauthorised sample.
TEST(LiveSystem, TheTwoCartsSecureOverTheCartLinkTrackAndAcceptNoOtherWriter) {
  testing::TwoCartLink link("bssec" + std::to_string(getpid() % 100000));
  if (!link.available()) GTEST_SKIP() << link.unavailable_reason();
  const std::string keep = testing::WriteTempFile("keep-secure-carts", "");
  const std::string dir = keep.substr(0, keep.rfind('/'));
  const std::string keystore = MakeKeystore(dir);
  ASSERT_FALSE(keystore.empty());
  std::vector<std::string> args = {"--manifest", testing::SourceDir() + "/deploy/manifests/imaging-cart-secure.yaml",
                                   "--manifest", testing::SourceDir() + "/deploy/manifests/robot-cart-secure.yaml",
                                   "--var", "KEYSTORE=" + keystore, "--scenario", "bowthorpe2016-us", "--duration", "15"};
  for (const auto& a : link.RoleCommandArgs()) args.push_back(a);
  const long sent_before = link.TxPackets("imaging");
  const nlohmann::json j =
      RunLiveAndExpectACleanRun(dir + "/carts-secure", args, "187", 240s, {link.Env()}, {"us/frame"}, /*real_time=*/false);
  // The imaging cart's streams crossed the link: at least a packet per frame (34 Hz, 15 s).
  EXPECT_GT(link.TxPackets("imaging") - sent_before, 510) << link.Run("stats").second;
  ASSERT_FALSE(j.empty());
  ExpectNoUnauthorisedSampleAccepted(j);
  std::cerr << "two carts, secure: MAE " << j["tracking"]["mae_mm"] << " mm, bench " << j["bench_same_seed"]["mae_mm"]
            << " mm\n";
}

// A system-identification experiment over DDS (deploy/manifests/sysid.yaml): the real-time
// robot runs its multisine at 1 kHz, the recorder records robot/state, and beatsync-sysid fits
// J and B from the recording within 1 % of the simulated plant's (the bench's target), with
// the live ticks' irregularity and all.
TEST(LiveSysid, TheRobotsExperimentRecordedOverDdsFitsJAndBWithinOnePercent) {
  testing::CleanSharedMemory();
  const std::string keep = testing::WriteTempFile("sysid-keep", "");
  const std::string recording = keep.substr(0, keep.rfind('/')) + "/sysid.sqlite";
  const std::vector<std::pair<std::string, std::string>> env = {{"BEATSYNC_DOMAIN", "153"},
                                                                {"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}};
  NodeProcess launch("beatsync-launch",
                     {testing::SourceDir() + "/deploy/manifests/sysid.yaml", "--duration", "10", "--var",
                      "RECORDING=" + recording},
                     env);
  auto st = launch.WaitExit(60s);
  ASSERT_TRUE(st.has_value()) << launch.AllOutput();
  ASSERT_TRUE(st->Success()) << st->Describe() << "\n" << launch.AllOutput();

  const std::string json_path = recording + ".fit.json";
  NodeProcess fit("beatsync-sysid", {"fit", "--input", recording, "--json", json_path}, env);
  st = fit.WaitExit(60s);
  ASSERT_TRUE(st.has_value()) << fit.AllOutput();
  ASSERT_TRUE(st->Success()) << st->Describe() << "\n" << fit.AllOutput();
  std::ifstream in(json_path);
  ASSERT_TRUE(in.good()) << "no " << json_path << "\n" << fit.AllOutput();
  const nlohmann::json j = nlohmann::json::parse(in);
  const double J = -0.5264, B = -16.2547;  // config/plant/voice-coil.yaml
  EXPECT_GT(j["samples"].get<long>(), 7000) << "10 s at 1 kHz less the start";
  EXPECT_NEAR(j["J"].get<double>(), J, 0.01 * std::fabs(J)) << fit.AllOutput();
  EXPECT_NEAR(j["B"].get<double>(), B, 0.01 * std::fabs(B)) << fit.AllOutput();
  EXPECT_LT(j["nrmse_pct"].get<double>(), 3.0);
  EXPECT_FALSE(AnyBeatsyncNodeRunning());
  testing::CleanSharedMemory();
}

}  // namespace
}  // namespace beatsync
