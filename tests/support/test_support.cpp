#include "test_support.hpp"

#include "beatsync/launcher/thread_report.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <thread>
#include <set>
#include <sstream>

#include <sys/prctl.h>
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

std::optional<std::string> NodeProcess::WaitForLogLine(const std::function<bool(const std::string&)>& match,
                                                       std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (true) {
    for (; scanned_err_ < stderr_.size(); ++scanned_err_)
      if (match(stderr_[scanned_err_])) return stderr_[scanned_err_++];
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
  // The folder is emptied on the test's first write: what an earlier run of the same test left
  // there (a machine's /tmp outlives a checkout) must not be read as this run's. It is kept
  // beside, as NAME.previous, for a failure that a run since would otherwise have erased.
  static std::mutex mutex;
  static std::set<std::string> emptied;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (emptied.insert(dir.string()).second && fs::exists(dir)) {
      const fs::path previous = dir.string() + ".previous";
      fs::remove_all(previous);
      fs::rename(dir, previous);
    }
  }
  fs::create_directories(dir);
  fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

struct HangWatch::State {
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  std::thread watcher;
};

HangWatch::HangWatch(std::string what, std::chrono::milliseconds timeout) : state_(std::make_shared<State>()) {
  state_->watcher = std::thread([state = state_, what = std::move(what), timeout] {
    std::unique_lock<std::mutex> lock(state->mutex);
    if (state->cv.wait_for(lock, timeout, [&] { return state->done; })) return;
    prctl(PR_SET_PTRACER, PR_SET_PTRACER_ANY);  // gdb, not a parent of this process, may attach
    std::fprintf(stderr, "HangWatch: %s did not end within %lld ms; the threads of this process:\n%s", what.c_str(),
                 static_cast<long long>(timeout.count()),
                 launch::DescribeThreads({{"test", static_cast<int>(getpid()), true}}, std::chrono::milliseconds(500))
                     .c_str());
    std::fflush(stderr);
    std::abort();
  });
}

HangWatch::~HangWatch() {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->done = true;
  }
  state_->cv.notify_all();
  state_->watcher.join();
}

std::string DecodeBase64(const std::string& text) {
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::uint32_t v = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const auto at = alphabet.find(c);
    if (at == std::string::npos) continue;  // line breaks
    v = (v << 6) | static_cast<std::uint32_t>(at);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((v >> bits) & 0xFF));
    }
  }
  return out;
}

HttpReply HttpGet(int port, const std::string& path, std::chrono::milliseconds timeout) {
  HttpReply reply;
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return reply;
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout.count() / 1000);
  tv.tv_usec = static_cast<suseconds_t>((timeout.count() % 1000) * 1000);
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return reply;
  }
  const std::string request = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  if (::send(fd, request.data(), request.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(request.size())) {
    ::close(fd);
    return reply;
  }
  std::string raw;
  char buf[65536];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) raw.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  const auto space = raw.find(' ');
  const auto body = raw.find("\r\n\r\n");
  if (raw.rfind("HTTP/1.", 0) != 0 || space == std::string::npos || body == std::string::npos) return reply;
  reply.status = std::atoi(raw.c_str() + space + 1);
  const std::string head = raw.substr(0, body);
  reply.body = raw.substr(body + 4);
  for (std::size_t at = 0; (at = head.find("\r\n", at)) != std::string::npos;) {
    at += 2;
    const auto colon = head.find(':', at);
    const auto end = head.find("\r\n", at);
    if (colon == std::string::npos || (end != std::string::npos && colon > end)) continue;
    std::string key = head.substr(at, colon - at);
    for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::string value = head.substr(colon + 1, end == std::string::npos ? std::string::npos : end - colon - 1);
    value.erase(0, value.find_first_not_of(' '));
    reply.headers[key] = value;
  }
  return reply;
}

}  // namespace beatsync::testing
