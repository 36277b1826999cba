// Helpers shared by the tests: locations of built programs and config/, and a driver for a
// node process whose output lines (JSON or text) the test waits on.
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "beatsync/common/process.hpp"
#include "beatsync/launcher/cart_link.hpp"

namespace beatsync::testing {

std::string BinDir();      // build/bin
std::string ConfigDir();   // config/
std::string SourceDir();   // the source tree
std::string BinPath(const std::string& program);

// Runs `fastdds shm clean`: removes segments a SIGKILLed participant left behind.
void CleanSharedMemory();

// A node process with every output line kept, so a test can wait for the one it needs.
class NodeProcess {
 public:
  // Starts BinPath(program) with args; env adds variables (e.g. BEATSYNC_DOMAIN).
  NodeProcess(const std::string& program, std::vector<std::string> args,
              std::vector<std::pair<std::string, std::string>> env = {});
  ~NodeProcess();

  ChildProcess& process() { return *process_; }
  // Reads output until `match` accepts a stdout line or the timeout passes.
  std::optional<std::string> WaitForLine(const std::function<bool(const std::string&)>& match,
                                         std::chrono::milliseconds timeout);
  // Like WaitForLine over stderr, where a node's log goes when its output is not a terminal.
  std::optional<std::string> WaitForLogLine(const std::function<bool(const std::string&)>& match,
                                            std::chrono::milliseconds timeout);
  // Like WaitForLine over stdout lines that parse as JSON objects.
  std::optional<nlohmann::json> WaitForJson(const std::function<bool(const nlohmann::json&)>& match,
                                            std::chrono::milliseconds timeout);
  // Stops it (SIGTERM, then SIGKILL) and reads the rest of its output.
  ExitStatus Stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));
  // Waits for it to end on its own and reads the rest of its output.
  std::optional<ExitStatus> WaitExit(std::chrono::milliseconds timeout);

  const std::vector<std::string>& stdout_lines() const { return stdout_; }
  const std::vector<std::string>& stderr_lines() const { return stderr_; }
  std::string AllOutput() const;

 private:
  void Pump(std::chrono::milliseconds timeout);
  std::unique_ptr<ChildProcess> process_;
  std::vector<std::string> stdout_;
  std::vector<std::string> stderr_;
  std::size_t scanned_ = 0;
  std::size_t scanned_err_ = 0;
};

// The two carts on this machine (deploy/netns/two-carts.sh): two network namespaces joined by
// a veth link, made by the constructor (if this machine allows it) and removed by the
// destructor, under a prefix of the test's own so that tests side by side do not meet.
class TwoCartLink {
 public:
  explicit TwoCartLink(const std::string& prefix);
  // False where namespaces cannot be made (not root, no CAP_SYS_ADMIN); unavailable_reason() says why.
  bool available() const { return link_.available(); }
  const std::string& unavailable_reason() const { return link_.unavailable_reason(); }
  // The script with its arguments (loss 5, partition on, stats); its exit code and output.
  std::pair<int, std::string> Run(const std::string& args) const;
  // The launcher's --role-command for each cart, and the environment a process needs to see
  // these namespaces (BEATSYNC_NETNS_PREFIX).
  std::vector<std::string> RoleCommandArgs() const;
  std::pair<std::string, std::string> Env() const { return link_.Env(); }
  // Packets each cart sent over the link so far.
  long TxPackets(const std::string& cart) const;

 private:
  launch::CartLink link_;
};

// A part of a test that must end within `timeout` (a participant's creation, a round of
// discovery). If it has not when the time is up, the stacks of every thread of the test
// process (kernel stacks, and gdb's where gdb is installed) go to stderr, which ctest keeps,
// and the process aborts: a hang is a failure that shows where it waits, not a silent timeout.
class HangWatch {
 public:
  HangWatch(std::string what, std::chrono::milliseconds timeout);
  ~HangWatch();  // disarms it
  HangWatch(const HangWatch&) = delete;
  HangWatch& operator=(const HangWatch&) = delete;

 private:
  struct State;
  std::shared_ptr<State> state_;
};

// Writes `text` to a fresh file under the test's temporary folder and returns its path. On the
// test's first call the folder's earlier contents move to NAME.previous, so it holds only this
// run's files, and the run before is still there to read.
std::string WriteTempFile(const std::string& name, const std::string& text);

// Standard base64 (RFC 4648) to bytes: images in JSON (the console's frames, DevTools' screenshots).
std::string DecodeBase64(const std::string& text);

// One HTTP GET to 127.0.0.1:port (status 0: no answer within `timeout`): the console's page
// and its /api/ paths.
struct HttpReply {
  int status = 0;
  std::map<std::string, std::string> headers;  // names in lower case
  std::string body;
};
HttpReply HttpGet(int port, const std::string& path, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));

}  // namespace beatsync::testing
