// The console's page in headless Chromium, over the whole live system: a drill
// (beatsync-drill) runs the single-host system with the console beside it, kills the motion
// predictor at 16 s and restarts it at 19 s. The page loads, its values change while the system
// runs and it keeps redrawing; its banner turns red when the monitor retracts, and
// green again once the system tracks. Screenshots of both are kept as the test's artefacts
// (build/test-artefacts/). Skipped, saying so, only where this machine has no Chromium.
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <iostream>
#include <sstream>
#include <thread>

#include "headless_chromium.hpp"
#include "test_support.hpp"

namespace beatsync {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::HeadlessChromium;
using testing::NodeProcess;
using Steady = std::chrono::steady_clock;

// A TCP port free on 127.0.0.1 now.
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t n = sizeof a;
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

std::string ArtefactDir() {
  const std::string dir = testing::BinDir() + "/../test-artefacts";
  std::filesystem::create_directories(dir);
  return std::filesystem::canonical(dir).string();
}

// Waits until `expression` is true in the page (or the timeout passes).
bool WaitInPage(HeadlessChromium& browser, const std::string& expression, std::chrono::seconds timeout) {
  const auto until = Steady::now() + timeout;
  while (Steady::now() < until) {
    if (browser.Evaluate("!!(" + expression + ")") == true) return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

void Save(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  std::cout << "screenshot: " << path << " (" << bytes.size() << " bytes)\n";
}

TEST(ConsolePage, ShowsTheLiveSystemAndTurnsRedWhenTheMonitorRetracts) {
  const auto chromium = HeadlessChromium::Find();
  if (!chromium) GTEST_SKIP() << "no Chromium on this machine (scripts/install-deps.sh installs Debian's chromium)";
  testing::CleanSharedMemory();
  const int port = FreePort();
  const std::string dir = ::testing::TempDir() + "console-page";
  std::filesystem::create_directories(dir);
  // The console's manifest on a port of the test's own.
  const std::string manifest = dir + "/console.yaml";
  {
    std::ifstream in(testing::SourceDir() + "/deploy/manifests/console.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string m = text.str();
    const std::string from = "CONSOLE_PORT=8765";
    ASSERT_NE(m.find(from), std::string::npos);
    m.replace(m.find(from), from.size(), "CONSOLE_PORT=" + std::to_string(port));
    std::ofstream(manifest) << m;
  }
  const std::string script = dir + "/console-drill.yaml";
  std::ofstream(script) << "name: console-page\n"
                           "description: the console beside the system; the predictor killed at 16 s, restarted at 19 s\n"
                           "scenario: bowthorpe2016-us\n"
                           "duration_s: 28\n"
                           "manifests: ["
                        << testing::SourceDir() << "/deploy/manifests/single-host.yaml, " << manifest
                        << "]\n"
                           "steps:\n"
                           "  - {at_s: 16.0, action: kill, node: motion-predictor}\n"
                           "  - {at_s: 19.0, action: restart, node: motion-predictor}\n";
  NodeProcess drill("beatsync-drill", {script, "--output-dir", dir + "/drill", "--no-plots"},
                    {{"BEATSYNC_DOMAIN", "199"}, {"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}});
  // Its output read all along: a drill whose pipe fills up blocks, and its steps run late.
  std::atomic<bool> drill_done{false};
  std::thread pump([&] {
    while (!drill_done.load()) drill.WaitForLine([](const std::string&) { return false; }, 200ms);
  });
  struct Join {
    std::atomic<bool>& done;
    std::thread& t;
    ~Join() {
      done = true;
      if (t.joinable()) t.join();
    }
  } join{drill_done, pump};
  const auto started = Steady::now();
  // The console answers once the drill has started it.
  bool up = false;
  while (!up && Steady::now() < started + 30s) {
    up = testing::HttpGet(port, "/api/info", 1000ms).status == 200;
    if (!up) std::this_thread::sleep_for(200ms);
  }
  ASSERT_TRUE(up) << "no console on port " << port;

  // Chromium once the system is up (docs/results.md, "Console": with Chromium started before
  // the system, imaging fell behind for the whole run in 3 of 5 runs on a 2-core host).
  HeadlessChromium browser(*chromium, dir + "/chromium-profile");
  // At 8 redraws a second: the test is about what the page shows; how fast it can show it on
  // this host is the benchmark's (at 25, beside the whole system, the page's Chromium took
  // enough of the 2 cores that imaging fell behind in some runs and the system never tracked).
  browser.Open("http://127.0.0.1:" + std::to_string(port) + "/?redraw_hz=8");
  ASSERT_TRUE(WaitInPage(browser, "window.beatsync && window.beatsync.connected", 20s)) << "the page never connected";
  // The system tracks, normally: a green banner, and every panel filling. (Where this host
  // does not let it track, the page must still show what the monitor says.)
  const bool tracked = WaitInPage(browser, "window.beatsync.mode === 'TRACKING'", 12s);
  if (!tracked) std::cout << "the system did not track within 12 s; mode " << browser.Evaluate("window.beatsync.mode").dump() << "\n";
  ASSERT_TRUE(WaitInPage(browser, "typeof window.beatsync.mode === 'string'", 5s)) << "no safety mode shown";
  const std::string snapshot =
      "({messages: beatsync.messages, updates: beatsync.updates, frames: beatsync.framesDrawn || 0,"
      " ecg: beatsync.ecg.length, waves: beatsync.waves.length, truth: beatsync.truth && beatsync.truth.poi_m,"
      " tool: beatsync.robot && beatsync.robot.position_m, heart: beatsync.heart && beatsync.heart.state,"
      " nodes: document.querySelectorAll('#nodes tbody tr').length,"
      " banner: getComputedStyle(document.getElementById('banner')).backgroundColor, mode: beatsync.mode,"
      " drawn: document.getElementById('banner').dataset.mode || 'NONE',"
      " error: document.getElementById('tracking-error').textContent, redraws: beatsync.redraws,"
      " redraw_ms: beatsync.redrawMs, redraw_ms_max: beatsync.redrawMsMax, visibility: document.visibilityState})";
  std::this_thread::sleep_for(1500ms);
  const json a = browser.Evaluate(snapshot);
  const auto t_a = Steady::now();
  std::this_thread::sleep_for(2000ms);
  const json b = browser.Evaluate(snapshot);
  const double span_s = std::chrono::duration<double>(Steady::now() - t_a).count();
  std::cout << "page: " << a.dump() << "\n   -> " << b.dump() << " over " << span_s << " s\n";
  Save(ArtefactDir() + "/console-page-tracking.png", browser.ScreenshotPng());
  // The banner's colour is the colour of the mode it shows (a retraction may come at any time on
  // a loaded host). The page draws what arrived at its next redraw, so the mode it shows may be
  // one redraw behind the last sample: it must catch up within a few redraws.
  const std::map<std::string, std::string> colour = {{"TRACKING", "rgb(27, 127, 59)"},
                                                     {"FEEDBACK_ONLY", "rgb(183, 121, 31)"},
                                                     {"RETRACT", "rgb(197, 48, 48)"},
                                                     {"ESTOP", "rgb(123, 16, 16)"}};
  for (const json* snap : {&a, &b}) {
    ASSERT_TRUE((*snap)["mode"].is_string()) << snap->dump();
    EXPECT_EQ((*snap)["banner"], colour.at((*snap)["drawn"])) << snap->dump();
  }
  const std::string banner_shows_mode = "document.getElementById('banner').dataset.mode === beatsync.mode";
  EXPECT_TRUE(WaitInPage(browser, banner_shows_mode, 2s)) << "the banner never showed the monitor's mode";
  EXPECT_GT(b["messages"].get<double>(), a["messages"].get<double>() + 20) << "samples keep coming";
  EXPECT_GT(b["frames"].get<double>(), a["frames"].get<double>()) << "frames keep being drawn";
  EXPECT_NE(b["truth"], a["truth"]) << "the heart moves";
  EXPECT_NE(b["tool"], a["tool"]) << "the tool follows";
  EXPECT_GT(b["ecg"].get<int>(), 0);
  EXPECT_GT(b["waves"].get<int>(), a["waves"].get<int>()) << "new P, QRS and T marks";
  EXPECT_TRUE(b["heart"].is_string());
  EXPECT_GE(b["nodes"].get<int>(), 10) << "a row per node";
  EXPECT_NE(b["error"], "-");
  const double redraw_hz = (b["updates"].get<double>() - a["updates"].get<double>()) / span_s;
  std::cout << "page redraws with new data: " << redraw_hz << " Hz (asked for 8)\n";
  // That it keeps redrawing is the test's; how fast (the 20 Hz target) is a benchmark's
  // (scripts/console_cost.sh, docs/results.md): the rate is the host's as much as the page's.
  EXPECT_GT(redraw_hz, 1.0) << "the page stopped redrawing";

  // The predictor dies at 16 s: the monitor retracts and the banner turns red with the reason.
  // Where the system never tracked (this 2-core host with Chromium beside the whole system, in
  // some runs), the monitor is retracting already: the banner must show that instead.
  const std::string retracted = tracked ? "beatsync.mode === 'RETRACT' && beatsync.modeReason.includes('motion/predicted')"
                                        : "beatsync.mode === 'RETRACT'";
  ASSERT_TRUE(WaitInPage(browser, retracted, 25s)) << "no retraction seen; mode " << browser.Evaluate("window.beatsync.mode").dump();
  // The banner red within a few redraws, with the monitor's reason (which the monitor may
  // update meanwhile: the check is of one moment's page).
  EXPECT_TRUE(WaitInPage(browser,
                         "document.getElementById('banner').dataset.mode === 'RETRACT' && "
                         "document.getElementById('banner-reason').textContent.includes(beatsync.modeReason)",
                         2s))
      << "the banner never showed the retraction and its reason: "
      << browser.Evaluate("document.getElementById('banner-reason').textContent").dump();
  const json red = browser.Evaluate(snapshot);
  Save(ArtefactDir() + "/console-page-retract.png", browser.ScreenshotPng());
  EXPECT_EQ(red["banner"], colour.at(red["drawn"])) << red.dump();
  const std::string reason = browser.Evaluate("document.getElementById('banner-reason').textContent");
  EXPECT_FALSE(reason.empty());
  if (tracked) {
    EXPECT_NE(reason.find("motion/predicted"), std::string::npos) << "the reason names the silent stream: " << reason;
  }
  // Restarted at 19 s, the system tracks again (if it tracked before) and the banner is green.
  if (tracked) {
    EXPECT_TRUE(WaitInPage(browser,
                           "window.beatsync.mode === 'TRACKING' && "
                           "getComputedStyle(document.getElementById('banner')).backgroundColor === 'rgb(27, 127, 59)'",
                           20s))
        << "mode " << browser.Evaluate("window.beatsync.mode").dump() << ", banner "
        << browser.Evaluate("getComputedStyle(document.getElementById('banner')).backgroundColor").dump();
  }

  drill_done = true;
  pump.join();
  const auto st = drill.WaitExit(120s);
  ASSERT_TRUE(st) << drill.AllOutput();
  testing::CleanSharedMemory();
}

}  // namespace
}  // namespace beatsync
