// What every beatsync program shares: its command-line options (CLI11), where config lives,
// how parameters are loaded and overridden, logging, clean shutdown on SIGINT/SIGTERM, and
// one clear line on stderr (exit code 2) for a bad input instead of a crash.
#pragma once

#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <functional>
#include <string>
#include <vector>

#include "beatsync/common/config.hpp"

namespace beatsync {

// The largest DDS domain id: Fast DDS maps a domain to UDP ports (7400 + 250 x domain + ...)
// that stay below 65536 only up to 232.
inline constexpr int kMaxDdsDomain = 232;

// The config/ folder: $BEATSYNC_CONFIG_DIR, else the source tree's config/ the build saw.
std::string DefaultConfigDir();

struct NodeOptions {
  std::string name;                // instance name, written as every sample's source_id
  std::string config_file;         // --config: parameter file (YAML)
  std::vector<std::string> sets;   // --set key=value overrides, applied after the file
  std::string config_dir;          // --config-dir: root of config/ (dds/, components/, ...)
  std::string dds_profile;         // --dds-profile: participant profile name
  int domain = 0;                  // --domain: DDS domain id
  std::string log_level = "info";  // --log-level
  int rt_priority = 0;             // --rt-priority: real-time (SCHED_RR) priority (0: normal scheduling)
  bool print_config = false;       // --print-config: print the resolved parameters as YAML and exit
  std::string faults_file;         // --faults: a drill's fault plan for this node (beatsync/common/fault_injection.hpp)
  std::string security_dir;        // --security: a keystore (deploy/security/make-keystore.sh); empty: no DDS-Security

  std::string DdsProfilesDir() const { return config_dir + "/dds"; }
};

// Adds --name, --config, --set, --config-dir, --dds-profile, --domain, --log-level, --rt-priority,
// --faults, --security.
// Defaults come from BEATSYNC_CONFIG_DIR, BEATSYNC_DDS_PROFILE ("single_host") and
// BEATSYNC_DOMAIN (0), BEATSYNC_SECURITY_DIR (none), so a launcher or test can move a whole system with the environment.
void AddNodeOptions(CLI::App& app, NodeOptions& options, const std::string& default_name);

// BEATSYNC_DOMAIN (0 when unset); throws CLI::ValidationError naming it when it is not an integer
// or not a DDS domain (0..kMaxDdsDomain).
int DefaultDomain();

// What every node does first, after parsing its command line and before it creates its
// participant or any thread: logging, SIGINT/SIGTERM handling, a fatal signal's report (the
// signal and the stack on stderr, then the default action), and with --rt-priority N > 0
// real-time scheduling (kRealTimePolicy, SCHED_RR; memory locked) that every thread it starts
// inherits: at kStartRtPriority first, then every thread raised to N once the node's discovery has
// settled (realtime_start.hpp).
// Without the privilege for that it warns and runs with normal scheduling. With --faults it
// installs the drill's fault plan (it needs BEATSYNC_RUN_EPOCH_NS) and says what it will do.
void StartNode(const NodeOptions& options);

// Puts the calling thread back on normal scheduling (for bulk work in a real-time node).
void UseNormalScheduling();

// For a thread of background work the loop still waits for (a simulator's frame renderer): in a
// real-time node (the calling thread runs real-time), real-time `rt_priority`, which should be
// below every node's loop and above kStartRtPriority (realtime_start.hpp) so that no node's
// start delays it; normal scheduling when `rt_priority` is 0 or the node is not real-time.
// The raise leaves it where it is.
void UseBackgroundPriority(int rt_priority);

// While it lives, the calling thread runs at real-time `priority` if it runs real-time at all
// (else nothing changes); threads started meanwhile (a Fast DDS participant's) inherit that.
class ScopedRtPriority {
 public:
  explicit ScopedRtPriority(int priority);
  ~ScopedRtPriority();
  ScopedRtPriority(const ScopedRtPriority&) = delete;
  ScopedRtPriority& operator=(const ScopedRtPriority&) = delete;

 private:
  int policy_ = 0;
  int previous_ = 0;
  bool at_base_ = false;  // it was at the node's base priority (realtime_start.hpp)
};

// Loads T from --config (if given) over T's defaults, then applies every --set.
template <typename T>
T LoadNodeConfig(const NodeOptions& options) {
  T value = options.config_file.empty() ? T{} : config::LoadFile<T>(options.config_file);
  if (options.config_file.empty()) config::Validate(value, "<defaults>");
  for (const auto& s : options.sets) config::ApplyOverride(value, s);
  return value;
}

// With --print-config, prints the resolved parameters (every key with its description) and
// returns true: the node's main then returns 0 without starting anything.
template <typename T>
bool PrintConfigIfAsked(const NodeOptions& options, const T& value) {
  if (!options.print_config) return false;
  std::cout << config::ToYaml(value);
  std::cout.flush();
  return true;
}

// Runs main's body (which parses `app`'s command line) and turns InputError (ConfigError,
// DdsError, ...), CLI11 errors and any std::exception into one line on stderr: exit code 2 for
// bad input, 1 for a failure at run time (also after Shutdown::RequestAfterFailure). --help
// prints the usage and exits 0.
int RunProgram(const std::string& name, CLI::App& app, const std::function<int()>& body);

// SIGINT/SIGTERM handling for a node's main loop.
class Shutdown {
 public:
  // Installs the handlers (idempotent).
  static void Install();
  static bool Requested();
  static void Request();
  // A failure off the main thread (a DDS callback that threw): requests the shutdown, and
  // RunProgram then exits 1 however the body returned. The caller has said what failed.
  static void RequestAfterFailure();
  static bool Failed();
  // Waits up to `timeout` for a request; true if one arrived.
  static bool WaitFor(std::chrono::nanoseconds timeout);
};

}  // namespace beatsync
