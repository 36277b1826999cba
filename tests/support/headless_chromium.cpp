#include "headless_chromium.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace beatsync::testing {

using nlohmann::json;
using namespace std::chrono_literals;

std::optional<std::string> HeadlessChromium::Find() {
  if (const char* env = std::getenv("BEATSYNC_CHROMIUM"); env != nullptr && *env != '\0') return std::string(env);
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : {"chromium", "chromium-browser"}) {
    std::size_t at = 0;
    while (at <= dirs.size()) {
      const auto colon = dirs.find(':', at);
      const std::string dir = dirs.substr(at, colon == std::string::npos ? std::string::npos : colon - at);
      const std::string candidate = dir + "/" + name;
      if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate;
      if (colon == std::string::npos) break;
      at = colon + 1;
    }
  }
  return std::nullopt;
}

HeadlessChromium::HeadlessChromium(const std::string& executable, const std::string& profile_dir, int width, int height) {
  std::filesystem::create_directories(profile_dir);
  SpawnOptions o;
  o.executable = executable;
  o.args = {"--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
            "--no-default-browser-check", "--disable-extensions", "--disable-background-networking",
            "--disable-background-timer-throttling", "--disable-renderer-backgrounding",
            "--remote-debugging-address=127.0.0.1", "--remote-debugging-port=0", "--user-data-dir=" + profile_dir,
            "--window-size=" + std::to_string(width) + "," + std::to_string(height), "about:blank"};
  // More flags for a site's Chromium (space-separated), e.g. a GPU it should use.
  if (const char* extra = std::getenv("BEATSYNC_CHROMIUM_FLAGS"); extra != nullptr) {
    std::istringstream words(extra);
    for (std::string w; words >> w;) o.args.insert(o.args.end() - 1, w);
  }
  process_ = ChildProcess::Spawn(o);
  std::string url, output;
  const auto until = std::chrono::steady_clock::now() + 30s;
  while (url.empty() && std::chrono::steady_clock::now() < until && !process_->Poll()) {
    for (const auto& [is_err, line] : process_->ReadLines(200ms)) {
      output += line + "\n";
      const auto at = line.find("DevTools listening on ");
      if (at != std::string::npos) url = line.substr(at + 22);
    }
  }
  if (url.empty()) throw std::runtime_error("headless Chromium (" + executable + ") gave no DevTools address in 30 s:\n" + output);
  devtools_ = std::make_unique<WsClient>(url, "", 10s);
}

double HeadlessChromium::CpuSeconds() const {
  // /proc/PID/stat: the command in parentheses (it may hold spaces), then the state, the parent
  // (field 4), and utime and stime (fields 14 and 15) in clock ticks.
  std::map<pid_t, pid_t> parent_of;
  std::map<pid_t, double> ticks_of;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "stat");
    std::string line;
    if (!std::getline(in, line)) continue;  // ended since it was listed
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    std::string field;
    std::vector<std::string> f;
    while (rest >> field) f.push_back(field);
    if (f.size() < 13) continue;
    const pid_t pid = std::stoi(name);
    parent_of[pid] = std::stoi(f[1]);
    ticks_of[pid] = std::stod(f[11]) + std::stod(f[12]);
  }
  std::set<pid_t> tree = {process_->pid()};
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& [pid, parent] : parent_of)
      if (tree.count(parent) && tree.insert(pid).second) grew = true;
  }
  double ticks = 0;
  for (pid_t pid : tree) ticks += ticks_of.count(pid) ? ticks_of[pid] : 0.0;
  return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

HeadlessChromium::~HeadlessChromium() {
  devtools_.reset();
  if (process_) process_->Stop(3000ms);
}

json HeadlessChromium::Call(const std::string& method, const json& params, bool in_tab) {
  const int id = next_id_++;
  json request = {{"id", id}, {"method", method}, {"params", params}};
  if (in_tab) request["sessionId"] = session_;
  devtools_->SendText(request.dump());
  const auto until = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < until) {
    auto m = devtools_->Receive(1000ms);
    if (!m) {
      if (!devtools_->open()) throw std::runtime_error("DevTools closed during " + method);
      continue;
    }
    const json reply = json::parse(m->data, nullptr, false);
    if (!reply.is_object() || !reply.contains("id") || reply["id"] != id) continue;  // an event, or another reply
    if (reply.contains("error")) throw std::runtime_error("DevTools " + method + ": " + reply["error"].dump());
    return reply["result"];
  }
  throw std::runtime_error("DevTools " + method + ": no reply in 30 s");
}

void HeadlessChromium::Open(const std::string& url) {
  const json target = Call("Target.createTarget", {{"url", url}}, false);
  const json attached = Call("Target.attachToTarget", {{"targetId", target["targetId"]}, {"flatten", true}}, false);
  session_ = attached["sessionId"];
  Call("Page.enable", json::object(), true);
  Call("Runtime.enable", json::object(), true);
}

json HeadlessChromium::Evaluate(const std::string& expression) {
  const json r = Call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", true}}, true);
  if (r.contains("exceptionDetails"))
    throw std::runtime_error("page: " + expression + ": " + r["exceptionDetails"].dump());
  return r["result"].value("value", json());
}

std::string HeadlessChromium::ScreenshotPng() {
  const json r = Call("Page.captureScreenshot", {{"format", "png"}, {"captureBeyondViewport", true}}, true);
  return DecodeBase64(r["data"]);
}

}  // namespace beatsync::testing
