// Headless Chromium driven over the DevTools protocol (a WebSocket of JSON commands): open a
// page, evaluate JavaScript in it, take a screenshot. For the console's page tests.
#pragma once

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>

#include "beatsync/common/process.hpp"
#include "test_support.hpp"
#include "ws_client.hpp"

namespace beatsync::testing {

class HeadlessChromium {
 public:
  // The Chromium program of this machine (BEATSYNC_CHROMIUM, else chromium or chromium-browser
  // in PATH); nullopt where there is none.
  static std::optional<std::string> Find();
  // Starts it with a profile of its own in `profile_dir` and connects to its DevTools. Throws
  // std::runtime_error with its output when it does not come up within 30 s.
  HeadlessChromium(const std::string& executable, const std::string& profile_dir, int width = 1100, int height = 1300);
  ~HeadlessChromium();

  // Opens `url` in a new tab (the tab the other calls act on).
  void Open(const std::string& url);
  // The value of a JavaScript expression in the tab (returnByValue); throws with the page's
  // exception text if it threw.
  nlohmann::json Evaluate(const std::string& expression);
  // The tab as a PNG file's bytes.
  std::string ScreenshotPng();
  // The CPU time (user and system) Chromium's processes have used so far, s: the browser and
  // every process below it in /proc (renderers, GPU and utility processes).
  double CpuSeconds() const;

 private:
  nlohmann::json Call(const std::string& method, const nlohmann::json& params, bool in_tab);
  std::unique_ptr<ChildProcess> process_;
  std::unique_ptr<WsClient> devtools_;
  std::string session_;
  int next_id_ = 1;
};

}  // namespace beatsync::testing
