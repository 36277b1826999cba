#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

namespace beatsync::testing {

std::string BinDir() { return BEATSYNC_TEST_BIN_DIR; }
std::string ConfigDir() { return BEATSYNC_TEST_CONFIG_DIR; }
std::string SourceDir() { return BEATSYNC_TEST_SOURCE_DIR; }
std::string BinPath(const std::string& program) { return BinDir() + "/" + program; }

TwoCartLink::TwoCartLink(const std::string& prefix) : link_(prefix, SourceDir() + "/deploy/netns/two-carts.sh") {}

std::pair<int, std::string> TwoCartLink::Run(const std::string& args) const {
  std::vector<std::string> words;
  std::istringstream in(args);
  for (std::string w; in >> w;) words.push_back(w);
  return link_.Run(words);
}

std::vector<std::string> TwoCartLink::RoleCommandArgs() const {
  std::vector<std::string> out;
  for (const auto& [role, command] : link_.RoleCommands()) {
    std::string joined;
    for (const auto& w : command) joined += (joined.empty() ? "" : " ") + w;
    out.push_back("--role-command");
    out.push_back(role + "=" + joined);
  }
  return out;
}

long TwoCartLink::TxPackets(const std::string& cart) const {
  const auto [rc, out] = Run("stats");
  if (rc != 0) return -1;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string name, key;
    long packets = -1;
    if (words >> name >> key >> packets && name == cart && key == "tx_packets") return packets;
  }
  return -1;
}

void CleanSharedMemory() { [[maybe_unused]] int rc = std::system("fastdds shm clean >/dev/null 2>&1"); }

NodeProcess::NodeProcess(const std::string& program, std::vector<std::string> args,
                         std::vector<std::pair<std::string, std::string>> env) {
  SpawnOptions o;
  o.executable = program.find('/') == std::string::npos ? BinPath(program) : program;
  o.args = std::move(args);
  o.env = std::move(env);
  process_ = ChildProcess::Spawn(o);
}

NodeProcess::~NodeProcess() {
  if (!process_->Poll()) process_->Stop(std::chrono::milliseconds(3000));
}

void NodeProcess::Pump(std::chrono::milliseconds timeout) {
  for (auto& [is_err, line] : process_->ReadLines(timeout)) (is_err ? stderr_ : stdout_).push_back(line);
}

std::optional<std::string> NodeProcess::WaitForLine(const std::function<bool(const std::string&)>& match,
                                                    std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (true) {
    for (; scanned_ < stdout_.size(); ++scanned_)
      if (match(stdout_[scanned_])) return stdout_[scanned_++];
    const auto now = std::chrono::steady_clock::now();
    if (now >= until || process_->OutputClosed()) return std::nullopt;
    Pump(std::min(std::chrono::duration_cast<std::chrono::milliseconds>(until - now), std::chrono::milliseconds(50)));
  }
}

std::optional<nlohmann::json> NodeProcess::WaitForJson(const std::function<bool(const nlohmann::json&)>& match,
                                                       std::chrono::milliseconds timeout) {
  std::optional<nlohmann::json> found;
  WaitForLine(
      [&](const std::string& line) {
        auto j = nlohmann::json::parse(line, nullptr, false);
        if (j.is_discarded() || !j.is_object() || !match(j)) return false;
        found = j;
        return true;
      },
      timeout);
  return found;
}

ExitStatus NodeProcess::Stop(std::chrono::milliseconds grace) {
  ExitStatus s = process_->Stop(grace);
  for (int i = 0; i < 20 && !process_->OutputClosed(); ++i) Pump(std::chrono::milliseconds(50));
  return s;
}

std::optional<ExitStatus> NodeProcess::WaitExit(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    Pump(std::chrono::milliseconds(20));
    if (auto s = process_->Poll()) {
      for (int i = 0; i < 20 && !process_->OutputClosed(); ++i) Pump(std::chrono::milliseconds(50));
      return s;
    }
  }
  return std::nullopt;
}

std::string NodeProcess::AllOutput() const {
  std::string s;
  for (const auto& l : stdout_) s += "out: " + l + "\n";
  for (const auto& l : stderr_) s += "err: " + l + "\n";
  return s;
}

std::string WriteTempFile(const std::string& name, const std::string& text) {
  namespace fs = std::filesystem;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::temp_directory_path() / "beatsync-tests" /
                 (info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("global"));
  fs::create_directories(dir);
  fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

}  // namespace beatsync::testing
