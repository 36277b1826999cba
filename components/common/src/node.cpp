#include "beatsync/common/node.hpp"

#include "beatsync/common/fault_injection.hpp"
#include "beatsync/common/realtime_start.hpp"

#include <execinfo.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>
#include <malloc.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <dirent.h>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <thread>

#include "beatsync/common/logging.hpp"

#ifndef BEATSYNC_DEFAULT_CONFIG_DIR
#error "BEATSYNC_DEFAULT_CONFIG_DIR must be defined by the build"
#endif

namespace beatsync {

namespace {
// The stack every thread a real-time node starts reserves (Fast DDS's threads run our DDS
// callbacks: the estimators' and the law's updates, a few KiB deep).
constexpr std::size_t kThreadStackBytes = 1 << 20;
std::string EnvOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? std::string(v) : fallback;
}

// The real-time start (realtime_start.hpp): when the node started, the last match or unmatch
// of one of its endpoints (steady ns; 0: none yet), and the real-time priority its threads run
// at outside a ScopedRtPriority (kStartRtPriority until the raise, then --rt-priority).
std::atomic<std::int64_t> g_start_ns{0};
std::atomic<std::int64_t> g_last_discovery_ns{0};
std::atomic<int> g_base_priority{0};

std::int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

static_assert(kRealTimePolicy == SCHED_RR, "realtime_start.hpp names SCHED_RR by its value");

// The calling thread's real-time priority, 0 if it is not real-time (kRealTimePolicy). By
// system call: glibc's pthread_getschedparam answers from a cache that the raise, done by
// thread id, never updates.
int OwnRtPriority() {
  if (sched_getscheduler(0) != kRealTimePolicy) return 0;
  sched_param p{};
  return sched_getparam(0, &p) == 0 ? p.sched_priority : 0;
}

// Sets every thread of this process that runs kRealTimePolicy `from` to `to`; threads at another
// priority (a bulk participant's) or policy (the host-stall probe's SCHED_FIFO, normal
// scheduling) keep theirs. Repeats until a pass finds none, for a thread started during a pass. Returns how many.
int RaiseThreads(int from, int to) {
  int raised = 0;
  for (int pass = 0; pass < 4; ++pass) {
    DIR* dir = opendir("/proc/self/task");
    if (dir == nullptr) return raised;
    int this_pass = 0;
    while (const dirent* e = readdir(dir)) {
      const int tid = std::atoi(e->d_name);
      if (tid <= 0 || sched_getscheduler(tid) != kRealTimePolicy) continue;
      sched_param p{};
      if (sched_getparam(tid, &p) != 0 || p.sched_priority != from) continue;
      p.sched_priority = to;
      if (sched_setscheduler(tid, kRealTimePolicy, &p) == 0) ++this_pass;
    }
    closedir(dir);
    raised += this_pass;
    if (this_pass == 0) break;
  }
  return raised;
}

// Raises the node's threads to `target` once its discovery has settled (ShouldRaiseToRealTime),
// from a thread of its own that then ends.
void RaiseWhenDiscoverySettles(int target) {
  std::thread([target] {
    const RealTimeRaiseOptions options;
    while (!Shutdown::Requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const std::int64_t now = SteadyNs();
      const std::int64_t last = g_last_discovery_ns.load();
      const double since_start_s = 1e-9 * static_cast<double>(now - g_start_ns.load());
      const std::optional<double> since_activity_s =
          last == 0 ? std::nullopt : std::optional<double>(1e-9 * static_cast<double>(now - last));
      if (!ShouldRaiseToRealTime(options, since_start_s, since_activity_s)) continue;
      g_base_priority = target;
      const int raised = RaiseThreads(kStartRtPriority, target);
      spdlog::info("real-time scheduling: {} threads raised from SCHED_RR {} to {}, {:.0f} ms after the start ({})",
                   raised, kStartRtPriority, target, 1e3 * since_start_s,
                   since_activity_s ? fmt::format("discovery quiet for {:.0f} ms", 1e3 * *since_activity_s)
                                    : std::string("no endpoint matched yet"));
      return;
    }
  }).detach();
}

volatile std::sig_atomic_t g_shutdown = 0;
std::atomic<bool> g_failed{false};
extern "C" void OnSignal(int) { g_shutdown = 1; }

// What a node that crashes says last: the signal and the stack, on stderr, with only
// async-signal-safe calls; then the default action (the exit status still names the signal).
char g_fatal_prefix[96] = "node";
extern "C" void OnFatalSignal(int sig) {
  const char* what = sig == SIGSEGV ? "SIGSEGV" : sig == SIGABRT ? "SIGABRT" : sig == SIGBUS ? "SIGBUS"
                   : sig == SIGFPE  ? "SIGFPE"  : sig == SIGILL  ? "SIGILL"  : "fatal signal";
  auto put = [](const char* s) { (void)!write(STDERR_FILENO, s, std::strlen(s)); };
  put(g_fatal_prefix);
  put(": ");
  put(what);
  put("; stack (resolve with addr2line -Cfe on this build):\n");
  void* frames[64];
  backtrace_symbols_fd(frames, backtrace(frames, 64), STDERR_FILENO);
  raise(sig);  // SA_RESETHAND restored the default action
}

void InstallFatalSignalReport(const std::string& name) {
  std::snprintf(g_fatal_prefix, sizeof g_fatal_prefix, "%s (pid %d)", name.c_str(), static_cast<int>(getpid()));
  void* warm[1];
  backtrace(warm, 1);  // the first call loads libgcc; not inside a signal handler
  // The main thread's handler runs on a stack of its own, so that an overflow there is reported too.
  static char alt_stack[64 * 1024];
  stack_t ss{};
  ss.ss_sp = alt_stack;
  ss.ss_size = sizeof alt_stack;
  sigaltstack(&ss, nullptr);
  struct sigaction sa {};
  sa.sa_handler = OnFatalSignal;
  sa.sa_flags = SA_ONSTACK | SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL}) sigaction(sig, &sa, nullptr);
}
}  // namespace

std::string DefaultConfigDir() { return EnvOr("BEATSYNC_CONFIG_DIR", BEATSYNC_DEFAULT_CONFIG_DIR); }

int DefaultDomain() {
  const std::string domain_env = EnvOr("BEATSYNC_DOMAIN", "0");
  try {
    std::size_t used = 0;
    const int domain = std::stoi(domain_env, &used);
    if (used == domain_env.size()) {
      if (domain < 0 || domain > kMaxDdsDomain)
        throw CLI::ValidationError("BEATSYNC_DOMAIN",
                                   "'" + domain_env + "' is outside the DDS domains 0.." + std::to_string(kMaxDdsDomain));
      return domain;
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::out_of_range&) {
  }
  throw CLI::ValidationError("BEATSYNC_DOMAIN", "'" + domain_env + "' is not an integer");
}

void AddNodeOptions(CLI::App& app, NodeOptions& options, const std::string& default_name) {
  options.name = default_name;
  options.config_dir = DefaultConfigDir();
  options.dds_profile = EnvOr("BEATSYNC_DDS_PROFILE", "single_host");
  options.domain = DefaultDomain();
  app.add_option("--name", options.name, "Instance name (every sample's source_id)")->capture_default_str();
  app.add_option("--config", options.config_file, "Parameter file (YAML)")->check(CLI::ExistingFile);
  app.add_option("--set", options.sets, "Override one parameter: path.to.key=value (repeatable)");
  app.add_option("--config-dir", options.config_dir, "Root of the config/ folder")->capture_default_str();
  app.add_option("--dds-profile", options.dds_profile, "Participant profile in config/dds")->capture_default_str();
  app.add_option("--domain", options.domain, "DDS domain id")->check(CLI::Range(0, kMaxDdsDomain))->capture_default_str();
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error")->capture_default_str();
  const std::string rt_env = EnvOr("BEATSYNC_RT_PRIORITY", "0");
  try {
    options.rt_priority = std::stoi(rt_env);
  } catch (const std::exception&) {
    throw CLI::ValidationError("BEATSYNC_RT_PRIORITY", "'" + rt_env + "' is not an integer");
  }
  app.add_option("--faults", options.faults_file,
                 "A drill's fault plan for this node (YAML; beatsync-drill writes it). Never in a normal run")
      ->check(CLI::ExistingFile);
  // Set but empty is a manifest whose keystore variable nobody filled in: never open silently.
  if (const char* keystore = std::getenv("BEATSYNC_SECURITY_DIR"); keystore != nullptr) {
    if (*keystore == '\0')
      throw CLI::ValidationError("BEATSYNC_SECURITY_DIR",
                                 "is set but empty: name a keystore (deploy/security/make-keystore.sh), or unset it for "
                                 "a system without DDS-Security");
    options.security_dir = keystore;
  }
  app.add_option("--security", options.security_dir,
                 "Keystore of DDS-Security identities and permissions (deploy/security/make-keystore.sh); the node "
                 "joins as identity --name")
      ->check(CLI::ExistingDirectory)
      ->capture_default_str();
  app.add_flag("--print-config", options.print_config, "Print the resolved parameters (YAML, with descriptions) and exit");
  app.add_option("--rt-priority", options.rt_priority, "Real-time (SCHED_RR) priority 1-99 for every thread (0: normal)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
}

void StartNode(const NodeOptions& options) {
  InitLogging(options.name, options.log_level);
  Shutdown::Install();
  // A node a launcher started ends with it: SIGTERM when the launcher dies, so that a launcher
  // SIGKILLed (a test's timeout) leaves no node running at a real-time priority behind it.
  if (const char* launcher = std::getenv("BEATSYNC_LAUNCHER_PID"); launcher != nullptr && *launcher != '\0') {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // the parent: the launcher, or a role's command it exec'd
    if (kill(static_cast<pid_t>(std::atoll(launcher)), 0) != 0 && errno == ESRCH) {  // gone before the line above
      spdlog::warn("its launcher (pid {}) has already ended; stopping", launcher);
      Shutdown::Request();
    }
  }
  InstallFatalSignalReport(options.name);
  if (!options.faults_file.empty()) {
    const FaultPlan plan = LoadFaultPlan(options.faults_file);
    const char* epoch = std::getenv("BEATSYNC_RUN_EPOCH_NS");
    char* end = nullptr;
    const long long epoch_ns = epoch ? std::strtoll(epoch, &end, 10) : 0;
    if (epoch == nullptr || end == epoch || *end != '\0' || epoch_ns <= 0)
      throw InputError("--faults " + options.faults_file + ": the plan's times are run times, and BEATSYNC_RUN_EPOCH_NS (" +
                       (epoch ? "'" + std::string(epoch) + "'" : std::string("unset")) + ") is not a positive integer");
    InstallNodeFaults(plan, epoch_ns);
    for (const auto& f : plan.faults) spdlog::warn("fault injection ({}): {}", options.faults_file, f.Describe());
  }
  if (options.rt_priority <= 0) return;
  // Locked memory: no page fault in the loop. Then FIFO scheduling, inherited by every thread
  // created from here on (Fast DDS's included), so a DDS thread holding a shared-memory port is
  // never preempted by ordinary load.
  //
  // MCL_ONFAULT locks each page when it is first touched instead of populating every mapping
  // whole: a thread's 8 MiB stack reservation or a peer's 8 MiB shared-memory segment costs the
  // pages used, not 8 MiB each (a node held 200 MiB resident that way, docs/results.md). A page,
  // once touched, stays: the loop's pages fault once, in its first periods.
  if (mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) != 0)
    spdlog::warn("--rt-priority {}: cannot lock memory ({}); continuing", options.rt_priority, std::strerror(errno));
  // Threads started from here on (Fast DDS's) reserve 1 MiB of stack, not the 8 MiB default.
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) == 0) {
    if (pthread_attr_setstacksize(&attr, kThreadStackBytes) != 0 || pthread_setattr_default_np(&attr) != 0)
      spdlog::warn("--rt-priority {}: cannot set the default thread stack size", options.rt_priority);
    pthread_attr_destroy(&attr);
  }
  // With memory locked every page is faulted in when it is mapped, and on a VM the first touch
  // of a page is slow. glibc would serve each 300 KB frame by its own mmap and give freed heap
  // back to the system, mapping anew at 34 Hz (the recorder's reception thread spent 5-10 ms
  // on the first frames). The heap keeps what it has, and large blocks come from it.
  if (mallopt(M_TRIM_THRESHOLD, -1) != 1 || mallopt(M_MMAP_THRESHOLD, 32 << 20) != 1)
    spdlog::warn("--rt-priority {}: mallopt refused; the heap may trim and mmap", options.rt_priority);
  // Every thread starts at kStartRtPriority and is raised to --rt-priority once the node's
  // discovery has settled (realtime_start.hpp: a start at the node's own priority disturbed
  // the loop it joined; SCHED_RR, for Fast DDS's threads that spin).
  const int start_priority = std::min(kStartRtPriority, options.rt_priority);
  sched_param p{};
  p.sched_priority = start_priority;
  if (sched_setscheduler(0, kRealTimePolicy, &p) != 0) {
    spdlog::warn("--rt-priority {}: cannot use SCHED_RR ({}); running with normal scheduling", options.rt_priority,
                 std::strerror(errno));
    return;
  }
  g_start_ns = SteadyNs();
  g_base_priority = start_priority;
  spdlog::info("real-time scheduling: SCHED_RR priority {}, from {} until its discovery settles", options.rt_priority,
               start_priority);
  if (options.rt_priority > start_priority) RaiseWhenDiscoverySettles(options.rt_priority);
}

bool ShouldRaiseToRealTime(const RealTimeRaiseOptions& options, double since_start_s,
                           std::optional<double> since_activity_s) {
  if (since_start_s < options.earliest_s) return false;
  if (since_start_s >= options.latest_s) return true;
  return since_activity_s.has_value() && *since_activity_s >= options.quiet_s;
}

void NoteDiscoveryActivity() { g_last_discovery_ns = SteadyNs(); }

void UseNormalScheduling() {
  sched_param p{};
  p.sched_priority = 0;
  sched_setscheduler(0, SCHED_OTHER, &p);  // this thread only (Linux), like the raise
}

void UseBackgroundPriority(int rt_priority) {
  if (rt_priority <= 0 || OwnRtPriority() == 0) {
    UseNormalScheduling();
    return;
  }
  sched_param p{};
  p.sched_priority = rt_priority;
  if (sched_setscheduler(0, kRealTimePolicy, &p) != 0)
    spdlog::warn("cannot set real-time priority {} ({}); staying at {}", rt_priority, std::strerror(errno),
                 OwnRtPriority());
}

ScopedRtPriority::ScopedRtPriority(int priority) {
  previous_ = OwnRtPriority();
  if (previous_ == 0) return;
  policy_ = kRealTimePolicy;
  // At the node's base priority, it returns to the base as it is then: the raise may come
  // while the scope lives, and skips a thread that is not at the start priority.
  at_base_ = previous_ == g_base_priority.load();
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, kRealTimePolicy, &p) != 0)
    spdlog::warn("cannot set real-time priority {}; staying at {}", priority, previous_);
}

ScopedRtPriority::~ScopedRtPriority() {
  if (policy_ != kRealTimePolicy) return;
  sched_param p{};
  p.sched_priority = at_base_ ? g_base_priority.load() : previous_;
  sched_setscheduler(0, kRealTimePolicy, &p);
}

int RunProgram(const std::string& name, CLI::App& app, const std::function<int()>& body) {
  try {
    const int rc = body();
    if (Shutdown::Failed() && rc == 0) {
      std::cerr << name << ": error: stopped after a failure reported above" << std::endl;
      return 1;
    }
    return rc;
  } catch (const CLI::ParseError& e) {
    // --help prints the usage and exits 0; any other command-line error is bad input: 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const config::ConfigError& e) {
    std::cerr << name << ": config error: " << e.what() << std::endl;
    return 2;
  } catch (const InputError& e) {
    std::cerr << name << ": error: " << e.what() << std::endl;
    return 2;
  } catch (const CLI::Error& e) {
    std::cerr << name << ": " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": error: " << e.what() << std::endl;
    return 1;
  }
}

void Shutdown::Install() {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool Shutdown::Requested() { return g_shutdown != 0; }

void Shutdown::Request() { g_shutdown = 1; }

void Shutdown::RequestAfterFailure() {
  g_failed = true;
  g_shutdown = 1;
}

bool Shutdown::Failed() { return g_failed.load(); }

bool Shutdown::WaitFor(std::chrono::nanoseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!Requested()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= until) return false;
    std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(until - now, std::chrono::milliseconds(20)));
  }
  return true;
}

}  // namespace beatsync
