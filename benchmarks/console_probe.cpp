// beatsync-console-probe: what a running console costs and gives, measured from outside.
// Attaches to the console on --port: `--stalled N` clients that subscribe to every channel and
// then never read again (a browser that froze), and, with --page, the console's own page in
// headless Chromium. For --seconds it samples, once a second, the page's redraws with new data
// and its messages, and the console's own health (its memory, from console/nodes) and send
// statistics, and Chromium's CPU; then prints one JSON object. scripts/console_cost.sh runs it
// beside the system.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "beatsync/console/foxglove.hpp"
#include "headless_chromium.hpp"
#include "test_support.hpp"
#include "ws_client.hpp"

namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using beatsync::testing::WsClient;

struct Options {
  int port = 8765;
  int stalled = 1;
  bool page = false;
  double seconds = 20.0;
  double wait_s = 30.0;
  double settle_s = 5.0;
  std::string chromium_profile = "/tmp/beatsync-console-probe-chromium";
};

json Summary(std::vector<double> v) {
  if (v.empty()) return nullptr;
  double sum = 0;
  for (double x : v) sum += x;
  std::sort(v.begin(), v.end());
  return {{"mean", sum / static_cast<double>(v.size())}, {"min", v.front()}, {"max", v.back()},
          {"median", v[v.size() / 2]}, {"samples", v.size()}};
}

int Run(const Options& o) {
  // Chromium first, then the console: its start takes seconds of both cores, which --settle
  // keeps out of what is measured.
  std::unique_ptr<beatsync::testing::HeadlessChromium> browser;
  if (o.page) {
    const auto chromium = beatsync::testing::HeadlessChromium::Find();
    if (!chromium) {
      std::cerr << "console-probe: --page needs Chromium (scripts/install-deps.sh installs Debian's chromium)\n";
      return 1;
    }
    browser = std::make_unique<beatsync::testing::HeadlessChromium>(*chromium, o.chromium_profile);
  }
  const auto until_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.wait_s);
  while (beatsync::testing::HttpGet(o.port, "/api/info", 1000ms).status != 200) {
    if (std::chrono::steady_clock::now() > until_up) {
      std::cerr << "console-probe: no console on 127.0.0.1:" << o.port << " within " << o.wait_s << " s\n";
      return 1;
    }
    std::this_thread::sleep_for(200ms);
  }
  const std::string url = "ws://127.0.0.1:" + std::to_string(o.port) + "/";
  // A watcher of console/nodes (the console's memory and send statistics).
  WsClient watcher(url, beatsync::console::foxglove::kSubprotocol, 10s);
  std::uint32_t nodes_channel = 0;
  std::vector<std::uint32_t> all_channels;
  while (all_channels.empty()) {
    auto m = watcher.Receive(10s);
    if (!m) {
      std::cerr << "console-probe: no advertise from the console\n";
      return 1;
    }
    if (m->binary) continue;
    const json j = json::parse(m->data);
    if (j["op"] != "advertise") continue;
    for (const auto& c : j["channels"]) {
      all_channels.push_back(c["id"]);
      if (c["topic"] == "console/nodes") nodes_channel = c["id"];
    }
  }
  watcher.SendText(json{{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", nodes_channel}}}}}.dump());
  std::vector<std::unique_ptr<WsClient>> stalled;
  for (int i = 0; i < o.stalled; ++i) {
    auto c = std::make_unique<WsClient>(url, beatsync::console::foxglove::kSubprotocol, 10s, 4096);
    json subs = json::array();
    for (std::size_t k = 0; k < all_channels.size(); ++k) subs.push_back({{"id", k + 1}, {"channelId", all_channels[k]}});
    c->SendText(json{{"op", "subscribe"}, {"subscriptions", subs}}.dump());
    // Stalled only once its subscription is served (a stall before the subscribe went out
    // would leave a client the console sends nothing to).
    bool served = false;
    for (auto until = std::chrono::steady_clock::now() + 10s; !served && std::chrono::steady_clock::now() < until;)
      if (auto m = c->Receive(500ms)) served = m->binary;
    if (!served) {
      std::cerr << "console-probe: a client's subscription got no message in 10 s\n";
      return 1;
    }
    c->Stall();
    stalled.push_back(std::move(c));
  }
  if (browser) {
    browser->Open("http://127.0.0.1:" + std::to_string(o.port) + "/");
    // Connected, subscribed, drawing.
    std::this_thread::sleep_for(std::chrono::duration<double>(o.settle_s));
  }
  std::vector<double> update_hz, message_hz, rss_kb, chromium_cpu, handle_ms, redraw_ms;
  json last_console;
  json before;
  auto snap = [&] {
    if (!browser) return json();
    json j = browser->Evaluate(
        "({u: beatsync.updates, m: beatsync.messages, t: performance.now(), h: beatsync.handleMsTotal, "
        "r: beatsync.redrawMsTotal})");
    j["cpu"] = browser->CpuSeconds();
    return j;
  };
  before = snap();
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds);
  auto next = std::chrono::steady_clock::now() + 1s;
  while (std::chrono::steady_clock::now() < end) {
    // The watcher reads until the next second.
    while (std::chrono::steady_clock::now() < next) {
      auto m = watcher.Receive(std::chrono::duration_cast<std::chrono::milliseconds>(next - std::chrono::steady_clock::now()) + 1ms);
      if (!m || !m->binary) continue;
      std::string error;
      auto f = beatsync::console::foxglove::ParseMessageData(m->data, &error);
      if (!f) continue;
      const json j = json::parse(f->payload);
      last_console = j["console"];
      for (const auto& n : j["nodes"])
        if (n["node"] == "console") rss_kb.push_back(n["rss_kb"].get<double>());
    }
    next += 1s;
    if (browser) {
      const json now = snap();
      const double dt = (now["t"].get<double>() - before["t"].get<double>()) / 1000.0;
      if (dt > 0) {
        update_hz.push_back((now["u"].get<double>() - before["u"].get<double>()) / dt);
        message_hz.push_back((now["m"].get<double>() - before["m"].get<double>()) / dt);
        chromium_cpu.push_back(100.0 * (now["cpu"].get<double>() - before["cpu"].get<double>()) / dt);
        handle_ms.push_back((now["h"].get<double>() - before["h"].get<double>()) / dt);
        redraw_ms.push_back((now["r"].get<double>() - before["r"].get<double>()) / dt);
      }
      before = now;
    }
  }
  json out = {{"port", o.port}, {"stalled_clients", o.stalled}, {"seconds", o.seconds}, {"console", last_console},
              {"console_rss_kb", Summary(rss_kb)}, {"console_rss_kb_first", rss_kb.empty() ? json() : json(rss_kb.front())},
              {"console_rss_kb_last", rss_kb.empty() ? json() : json(rss_kb.back())}};
  if (browser) {
    out["page_update_hz"] = Summary(update_hz);
    out["page_message_hz"] = Summary(message_hz);
    out["page_update_hz_per_second"] = update_hz;
    // Chromium's processes' CPU, % of a core; and of it, what the page's script spent in its
    // message handler and in its redraws, ms a second (the rest is Chromium's own: decoding,
    // painting, compositing, the WebSocket).
    out["chromium_cpu_percent"] = Summary(chromium_cpu);
    out["page_handle_ms_per_s"] = Summary(handle_ms);
    out["page_redraw_ms_per_s"] = Summary(redraw_ms);
  }
  std::cout << out.dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"beatsync-console-probe: stalled clients and the page against a running console, measured"};
  Options o;
  app.add_option("--port", o.port, "The console's port on 127.0.0.1")->capture_default_str();
  app.add_option("--stalled", o.stalled, "Clients that subscribe to every channel, then never read")
      ->check(CLI::Range(0, 64))->capture_default_str();
  app.add_flag("--page", o.page, "Also open the console's page in headless Chromium and measure its redraws");
  app.add_option("--seconds", o.seconds, "How long to measure, s")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--wait", o.wait_s, "How long to wait for the console to answer, s")->capture_default_str();
  app.add_option("--settle", o.settle_s, "With --page: how long after opening the page before measuring, s")->capture_default_str();
  app.add_option("--chromium-profile", o.chromium_profile, "Chromium's profile folder")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    return Run(o);
  } catch (const std::exception& e) {
    std::cerr << "console-probe: " << e.what() << "\n";
    return 1;
  }
}
