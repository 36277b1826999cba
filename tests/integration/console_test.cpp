// beatsync-console over real DDS and real sockets, each test on a DDS domain of its own with
// the simulator as the system: the page over HTTP; a Foxglove-protocol client written here
// subscribes to topics and decodes their messages; a client that stops reading loses data
// messages, while the console's memory stays flat and another client keeps its rate; a
// recording plays back with its clock, pauses and seeks; bad input is an error that names it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "beatsync/console/foxglove.hpp"
#include "test_support.hpp"
#include "ws_client.hpp"

namespace beatsync {
namespace {

namespace fox = console::foxglove;
using namespace std::chrono_literals;
using nlohmann::json;
using testing::NodeProcess;
using testing::WsClient;
using Steady = std::chrono::steady_clock;

constexpr int kDomainFoxglove = 152;
constexpr int kDomainStalled = 153;
constexpr int kDomainReplay = 154;

std::vector<std::pair<std::string, std::string>> Env(int domain) {
  return {{"BEATSYNC_DOMAIN", std::to_string(domain)}, {"BEATSYNC_CONFIG_DIR", testing::ConfigDir()}};
}

// The port a console logged it serves on ("console: http://127.0.0.1:PORT/").
int ConsolePort(NodeProcess& console) {
  const std::string marker = "console: http://127.0.0.1:";
  const auto line = console.WaitForLogLine([&](const std::string& l) { return l.find(marker) != std::string::npos; }, 20s);
  if (!line) return 0;
  return std::atoi(line->c_str() + line->find(marker) + marker.size());
}

std::unique_ptr<NodeProcess> StartConsole(int domain, std::vector<std::string> args = {}) {
  args.insert(args.begin(), {"--set", "port=0"});
  return std::make_unique<NodeProcess>("beatsync-console", args, Env(domain));
}

// A Foxglove client: connects, reads serverInfo and advertise, subscribes by topic.
struct FoxgloveClient {
  std::unique_ptr<WsClient> ws;
  json server_info;
  std::map<std::string, json> channels;  // by topic
  std::map<std::uint32_t, std::string> subscriptions;

  explicit FoxgloveClient(int port, int receive_buffer_bytes = 0) {
    ws = std::make_unique<WsClient>("ws://127.0.0.1:" + std::to_string(port) + "/", fox::kSubprotocol, 10s,
                                    receive_buffer_bytes);
    while (server_info.is_null() || channels.empty()) {
      auto m = ws->Receive(10s);
      if (!m) throw std::runtime_error("no serverInfo and advertise in 10 s");
      if (m->binary) continue;
      const json j = json::parse(m->data);
      if (j["op"] == "serverInfo") server_info = j;
      if (j["op"] == "advertise")
        for (const auto& c : j["channels"]) channels[c["topic"]] = c;
    }
  }
  void Subscribe(std::uint32_t id, const std::string& topic) {
    subscriptions[id] = topic;
    ws->SendText(json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channels.at(topic)["id"]}}}}}.dump());
  }
  // The next channel message (its topic, its time, its JSON), skipping text and Time frames.
  struct Sample {
    std::string topic;
    std::uint32_t subscription = 0;
    std::uint64_t time_ns = 0;
    json value;
  };
  std::optional<Sample> Next(std::chrono::milliseconds timeout, std::vector<std::uint64_t>* times = nullptr,
                             std::vector<json>* statuses = nullptr) {
    const auto until = Steady::now() + timeout;
    while (Steady::now() < until) {
      auto m = ws->Receive(std::chrono::duration_cast<std::chrono::milliseconds>(until - Steady::now()) + 1ms);
      if (!m) return std::nullopt;
      if (!m->binary) {
        if (statuses) statuses->push_back(json::parse(m->data));
        continue;
      }
      if (static_cast<std::uint8_t>(m->data[0]) == fox::kOpTime) {
        if (times && m->data.size() == 9) {
          std::uint64_t t = 0;
          for (int i = 0; i < 8; ++i) t |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(m->data[1 + i])) << (8 * i);
          times->push_back(t);
        }
        continue;
      }
      std::string error;
      auto f = fox::ParseMessageData(m->data, &error);
      if (!f) throw std::runtime_error(error);
      Sample s;
      s.subscription = f->subscription_id;
      s.topic = subscriptions.count(f->subscription_id) ? subscriptions[f->subscription_id] : "?";
      s.time_ns = f->receive_time_ns;
      s.value = json::parse(f->payload);
      return s;
    }
    return std::nullopt;
  }
};

TEST(Console, ServesItsPageAndAFoxgloveClientDecodesTheTopicsItSubscribesTo) {
  testing::CleanSharedMemory();
  NodeProcess simulator("beatsync-simulator", {"--scenario", "bowthorpe2016-us"}, Env(kDomainFoxglove));
  auto console = StartConsole(kDomainFoxglove);
  const int port = ConsolePort(*console);
  ASSERT_GT(port, 0) << console->AllOutput();

  // The page and its files, from the program itself.
  const auto page = testing::HttpGet(port, "/");
  ASSERT_TRUE(page.headers.count("content-type")) << page.status;
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.headers.at("content-type").find("text/html"), std::string::npos);
  EXPECT_NE(page.body.find("<title>beatsync console</title>"), std::string::npos);
  const auto script = testing::HttpGet(port, "/console.js");
  EXPECT_EQ(script.status, 200);
  EXPECT_NE(script.body.find("foxglove.websocket.v1"), std::string::npos);
  EXPECT_EQ(testing::HttpGet(port, "/no-such-file").status, 404);
  const auto info = testing::HttpGet(port, "/api/info");
  EXPECT_EQ(info.status, 200);
  EXPECT_EQ(json::parse(info.body)["mode"], "live");

  // A WebSocket client that does not speak the protocol is refused.
  EXPECT_THROW(WsClient("ws://127.0.0.1:" + std::to_string(port) + "/", "", 5s), std::runtime_error);

  FoxgloveClient client(port);
  EXPECT_EQ(client.server_info["op"], "serverInfo");
  EXPECT_EQ(client.ws->subprotocol(), fox::kSubprotocol);
  ASSERT_TRUE(client.channels.count("sim/truth"));
  ASSERT_TRUE(client.channels.count("us/frame"));
  ASSERT_TRUE(client.channels.count("console/nodes"));
  EXPECT_FALSE(client.channels.count("ping")) << "not served by default";
  const json& truth_channel = client.channels["sim/truth"];
  EXPECT_EQ(truth_channel["encoding"], "json");
  EXPECT_EQ(truth_channel["schemaEncoding"], "jsonschema");
  const json truth_schema = json::parse(truth_channel["schema"].get<std::string>());
  EXPECT_TRUE(truth_schema["properties"].contains("poi_m"));
  EXPECT_EQ(client.channels["us/frame"]["schemaName"], "foxglove.CompressedImage");

  client.Subscribe(1, "sim/truth");
  client.Subscribe(2, "us/frame");
  int truths = 0, frames = 0;
  std::int64_t last_seq = -1;
  const auto until = Steady::now() + 4s;
  while (Steady::now() < until) {
    auto s = client.Next(1s);
    if (!s) continue;
    if (s->topic == "sim/truth") {
      ++truths;
      const json& v = s->value;
      for (const auto& [key, prop] : truth_schema["properties"].items()) EXPECT_TRUE(v.contains(key)) << key;
      EXPECT_EQ(v["source_id"], "simulator");
      EXPECT_GT(v["seq"].get<std::int64_t>(), last_seq) << "in order";
      last_seq = v["seq"].get<std::int64_t>();
      ASSERT_TRUE(v["poi_m"].is_number()) << v.dump();
      EXPECT_LT(std::abs(v["poi_m"].get<double>()), 0.05) << "a heart's motion, m";
      EXPECT_EQ(static_cast<std::int64_t>(s->time_ns), v["reception_ns"].get<std::int64_t>());
    } else if (s->topic == "us/frame") {
      ++frames;
      EXPECT_EQ(s->value["format"], "jpeg");
      EXPECT_EQ(s->value["data"].get<std::string>().rfind("/9j/", 0), 0u) << "a JPEG (FF D8 FF) in base64";
      EXPECT_GT(s->value["width"].get<int>(), 0);
    }
  }
  // 100 Hz truth and 34 Hz frames for 4 s; the bounds leave room for a loaded machine.
  EXPECT_GT(truths, 100) << "sim/truth samples in 4 s";
  EXPECT_GT(frames, 20) << "frames in 4 s";

  // Unsubscribed: no more of that channel.
  client.ws->SendText(json{{"op", "unsubscribe"}, {"subscriptionIds", {1}}}.dump());
  const auto settle = Steady::now() + 500ms;
  while (Steady::now() < settle) client.Next(100ms);
  int after = 0;
  const auto watch = Steady::now() + 1500ms;
  while (Steady::now() < watch)
    if (auto s = client.Next(200ms); s && s->subscription == 1) ++after;
  EXPECT_EQ(after, 0);

  EXPECT_TRUE(console->Stop().Success()) << console->AllOutput();
  EXPECT_TRUE(simulator.Stop().Success());
}

// Memory of a process, kB (VmRSS).
long RssKb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

TEST(Console, AClientThatStopsReadingLosesDataWhileTheConsolesMemoryStaysFlatAndOthersKeepTheirRate) {
  testing::CleanSharedMemory();
  NodeProcess simulator("beatsync-simulator", {"--scenario", "bowthorpe2016-us"}, Env(kDomainStalled));
  // Big frames, a small queue: the stalled client backs up within a second.
  auto console = StartConsole(kDomainStalled, {"--set", "frame_max_width=640", "--set", "jpeg_quality=100", "--set",
                                               "client_queue_kib=256", "--set", "client_drop_kib=1024"});
  const int port = ConsolePort(*console);
  ASSERT_GT(port, 0) << console->AllOutput();
  FoxgloveClient steady_client(port);
  // Its receive buffer 256 KiB: a few loopback segments (64 KiB). One smaller than a segment
  // (4 KiB here once) never advertises an open window by itself: the console's kernel sent
  // only on its zero-window probes (40 KB/s), whose backoff during the stall outlasted the
  // 10 s after Resume (a failure 1 run in 4 on a loaded machine).
  FoxgloveClient stalled(port, 256 * 1024);
  steady_client.Subscribe(1, "sim/truth");
  steady_client.Subscribe(2, "console/nodes");
  stalled.Subscribe(1, "us/frame");
  stalled.Subscribe(2, "sim/truth");
  stalled.Subscribe(3, "ecg/samples");
  auto count_truths = [&](std::chrono::milliseconds span, json* last_nodes) {
    int n = 0;
    const auto until = Steady::now() + span;
    while (Steady::now() < until) {
      auto s = steady_client.Next(200ms);
      if (!s) continue;
      if (s->topic == "sim/truth") ++n;
      if (s->topic == "console/nodes" && last_nodes) *last_nodes = s->value;
    }
    return n;
  };
  // Both read for a while; the stalled one drains what it got.
  json nodes;
  count_truths(1s, &nodes);
  while (stalled.Next(10ms)) {
  }
  const int before = count_truths(3s, &nodes);
  const long rss_at_stall = RssKb(console->process().pid());
  stalled.ws->Stall();
  const int during = count_truths(8s, &nodes);
  const long rss_after = RssKb(console->process().pid());
  ASSERT_TRUE(nodes.contains("console")) << nodes.dump();
  const json& stats = nodes["console"];
  std::cout << "sim/truth at the other client: " << before / 3.0 << " Hz before, " << during / 8.0
            << " Hz with a client stalled; console RSS " << rss_at_stall << " -> " << rss_after << " kB; "
            << stats.dump() << "\n";
  EXPECT_GT(stats["data_dropped"].get<std::uint64_t>(), 0u) << "the stalled client's data was dropped";
  EXPECT_EQ(stats["clients_dropped"], 0) << "data alone never disconnects a client";
  EXPECT_EQ(stats["clients"], 2);
  // The other client keeps its rate (the bound allows a loaded machine's variation, not a
  // console that waits on the stalled socket, which would give it nothing).
  EXPECT_GT(during / 8.0, 0.6 * before / 3.0);
  // The stalled client's queue is bounded: 256 KiB of queue plus the sockets' buffers.
  EXPECT_LT(rss_after - rss_at_stall, 32 * 1024) << "kB";
  // It reads again: what is queued comes, then new samples.
  stalled.ws->Resume();
  bool fresh = false;
  std::map<std::string, int> after_resume;  // what did come, by topic, for a failure's message
  std::vector<json> statuses;
  const auto until = Steady::now() + 10s;
  while (!fresh && Steady::now() < until) {
    auto s = stalled.Next(500ms, nullptr, &statuses);
    if (s) ++after_resume[s->topic];
    fresh = s && s->topic == "sim/truth";
  }
  if (!fresh) {
    // The console's own count of what it sent and dropped, now (a failure once, in a full
    // fresh-clone run of the suite, was not reproduced alone).
    count_truths(1s, &nodes);
    std::string came;
    for (const auto& [topic, n] : after_resume) came += " " + topic + "=" + std::to_string(n);
    std::string said;
    for (const auto& st : statuses) said += " " + st.dump();
    ADD_FAILURE() << "nothing after Resume: in 10 s the stalled client got" << (came.empty() ? " nothing" : came)
                  << "; its socket " << (stalled.ws->open() ? "open" : "closed") << "; text messages:"
                  << (said.empty() ? " none" : said) << "; the console now: " << nodes["console"].dump();
  }
  EXPECT_TRUE(console->Stop().Success()) << console->AllOutput();
  EXPECT_TRUE(simulator.Stop().Success());
}

TEST(Console, ARecordingPlaysBackWithItsClockPausesAndSeeks) {
  testing::CleanSharedMemory();
  const std::string dir = ::testing::TempDir() + "console-replay";
  std::filesystem::create_directories(dir);
  const std::string recording = dir + "/run.sqlite";
  {
    NodeProcess recorder("beatsync-recorder", {"--output", recording, "--set", "host_probe=false"}, Env(kDomainReplay));
    ASSERT_TRUE(recorder.WaitForLogLine([](const std::string& l) { return l.find("recording") != std::string::npos; }, 20s))
        << recorder.AllOutput();
    NodeProcess simulator("beatsync-simulator", {"--scenario", "bowthorpe2016-us"}, Env(kDomainReplay));
    std::this_thread::sleep_for(5s);
    EXPECT_TRUE(simulator.Stop().Success());
    EXPECT_TRUE(recorder.Stop().Success()) << recorder.AllOutput();
  }
  auto console = StartConsole(kDomainReplay, {"--recording", recording});
  const int port = ConsolePort(*console);
  ASSERT_GT(port, 0) << console->AllOutput();
  FoxgloveClient client(port);
  EXPECT_EQ(client.server_info["metadata"]["mode"], "replay");
  client.Subscribe(1, "sim/truth");
  std::vector<std::uint64_t> times;
  std::vector<json> truths;
  const auto until = Steady::now() + 2s;
  while (Steady::now() < until)
    if (auto s = client.Next(200ms, &times)) truths.push_back(s->value);
  ASSERT_GT(truths.size(), 50u);
  ASSERT_GT(times.size(), 3u) << "the replay's clock (Time messages)";
  for (std::size_t i = 1; i < times.size(); ++i) EXPECT_GE(times[i], times[i - 1]);

  auto state = json::parse(testing::HttpGet(port, "/api/replay").body);
  const std::int64_t start = state["start_ns"], end = state["end_ns"];
  EXPECT_GT(end - start, 3'000'000'000) << state.dump();
  EXPECT_GE(truths.front()["reception_ns"].get<std::int64_t>(), start);

  // Paused: the position holds and nothing more comes.
  state = json::parse(testing::HttpGet(port, "/api/replay?pause").body);
  EXPECT_FALSE(state["playing"].get<bool>());
  const std::int64_t held = state["position_ns"];
  while (client.Next(300ms)) {
  }
  EXPECT_FALSE(client.Next(700ms)) << "a sample while paused";
  EXPECT_EQ(json::parse(testing::HttpGet(port, "/api/replay").body)["position_ns"], held);

  // Seek 1 s in and play: the samples come from there.
  const std::int64_t target = start + 1'000'000'000;
  state = json::parse(testing::HttpGet(port, "/api/replay?seek_ns=" + std::to_string(target) + "&play").body);
  EXPECT_TRUE(state["playing"].get<bool>());
  auto s = client.Next(3s);
  ASSERT_TRUE(s);
  EXPECT_GE(s->value["reception_ns"].get<std::int64_t>(), target);
  EXPECT_LT(s->value["reception_ns"].get<std::int64_t>(), target + 500'000'000);

  // Bad requests say what is wrong.
  auto bad = testing::HttpGet(port, "/api/replay?speed=0");
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(bad.body.find("speed"), std::string::npos) << bad.body;
  EXPECT_EQ(testing::HttpGet(port, "/api/replay?seek_ns=soon").status, 400);
  EXPECT_TRUE(console->Stop().Success()) << console->AllOutput();

  // A file that is not a recording is an error naming it, and the console does not start.
  const std::string junk = dir + "/junk.sqlite";
  std::ofstream(junk) << "not a database";
  NodeProcess refused("beatsync-console", {"--set", "port=0", "--recording", junk}, Env(kDomainReplay));
  const auto exit = refused.WaitExit(20s);
  ASSERT_TRUE(exit);
  EXPECT_FALSE(exit->Success());
  EXPECT_NE(refused.AllOutput().find(junk), std::string::npos) << refused.AllOutput();
}

TEST(Console, ABadAddressOrPortInUseIsAnErrorNamingIt) {
  auto first = StartConsole(kDomainReplay);
  const int port = ConsolePort(*first);
  ASSERT_GT(port, 0) << first->AllOutput();
  NodeProcess second("beatsync-console", {"--set", "port=" + std::to_string(port)}, Env(kDomainReplay));
  auto exit = second.WaitExit(20s);
  ASSERT_TRUE(exit);
  EXPECT_FALSE(exit->Success());
  EXPECT_NE(second.AllOutput().find("cannot listen on 127.0.0.1:" + std::to_string(port)), std::string::npos)
      << second.AllOutput();
  NodeProcess bad("beatsync-console", {"--set", "address=localhost-ish"}, Env(kDomainReplay));
  exit = bad.WaitExit(20s);
  ASSERT_TRUE(exit);
  EXPECT_FALSE(exit->Success());
  EXPECT_NE(bad.AllOutput().find("'localhost-ish' is not an IP address"), std::string::npos) << bad.AllOutput();
  EXPECT_TRUE(first->Stop().Success());
}

}  // namespace
}  // namespace beatsync
