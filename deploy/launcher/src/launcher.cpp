#include "beatsync/launcher/launcher.hpp"

#include <poll.h>
#include <signal.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/error.hpp"
#include "beatsync/common/node.hpp"
#include "beatsync/common/process.hpp"
#include "beatsync/common/shm_ports.hpp"
#include "beatsync/launcher/thread_report.hpp"

namespace beatsync::launch {
namespace {

struct Running {
  const NodeEntry* entry;
  SpawnOptions spawn;
  std::unique_ptr<ChildProcess> process;
  std::optional<ExitStatus> status;
  bool died = false;  // ended before the launcher asked it to stop
  bool ended_by_action = false;  // a drill's action ended it
  int restarts = 0;
  // Its newest stderr lines, repeated after the outcome table if it did not end cleanly: a
  // crash's own message (an assertion, an uncaught exception) is otherwise lost among the
  // other nodes' output.
  std::deque<std::string> last_stderr;
  std::int64_t started_steady_ns = 0;  // when this process was started
  bool wrote = false;                  // it has written a line since
  bool hang_reported = false;
};

constexpr std::size_t kLastStderrLines = 20;

// Participant ids for restarted nodes (BEATSYNC_PARTICIPANT_ID_BASE): blocks of 4 from 40 to
// 115, above the ones a run's first starts take (0 up), each given out again only after every
// other block (a dead process's shared-memory ports stay mapped by the writers that served it).
class ParticipantIdBlocks {
 public:
  ParticipantIdBlocks() {
    for (int b = 40; b + 3 <= 115; b += 4) free_.push_back(b);
  }
  // The block for node's new process; the one its previous process had goes to the back.
  int Take(const std::string& node) {
    if (auto it = held_.find(node); it != held_.end()) free_.push_back(it->second);
    const int b = free_.front();
    free_.pop_front();
    held_[node] = b;
    return b;
  }

 private:
  std::deque<int> free_;
  std::map<std::string, int> held_;
};

void Forward(Running& r, std::chrono::milliseconds timeout) {
  for (auto& [is_err, line] : r.process->ReadLines(timeout)) {
    r.wrote = true;
    std::FILE* out = is_err ? stderr : stdout;
    std::fprintf(out, "[%s] %s\n", r.entry->name.c_str(), line.c_str());
    std::fflush(out);
    if (!is_err) continue;
    r.last_stderr.push_back(line);
    if (r.last_stderr.size() > kLastStderrLines) r.last_stderr.pop_front();
  }
}

// Waits up to `timeout` for output from any child and forwards what arrived.
void PumpOutput(std::vector<Running>& nodes, std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds;
  std::vector<std::size_t> owner;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (int fd : {nodes[i].process->stdout_fd(), nodes[i].process->stderr_fd()}) {
      if (fd < 0) continue;
      fds.push_back({fd, POLLIN, 0});
      owner.push_back(i);
    }
  }
  if (fds.empty()) {
    std::this_thread::sleep_for(timeout);
    return;
  }
  if (poll(fds.data(), fds.size(), static_cast<int>(timeout.count())) <= 0) return;
  std::set<std::size_t> ready;
  for (std::size_t k = 0; k < fds.size(); ++k)
    if (fds[k].revents != 0) ready.insert(owner[k]);
  for (std::size_t i : ready) Forward(nodes[i], std::chrono::milliseconds(0));
}

// The launcher's own lines go to stderr, prefixed "launch:"; nodes' stdout stays on stdout.
template <typename... Args>
void Report(const char* fmt, Args... args) {
  std::fprintf(stderr, fmt, args...);
  std::fflush(stderr);
}

// Removes the shared-memory ports of the nodes' domain (BEATSYNC_DOMAIN, as they take it) that
// no process maps.
void RemoveStalePorts() {
  const StaleShmPorts stale = RemoveStaleShmPorts(DefaultDomain());
  if (!stale.not_checked.empty())
    Report("launch: stale shared-memory ports not checked (%s)\n", stale.not_checked.c_str());
  if (!stale.removed.empty())
    Report("launch: removed %zu stale shared-memory port(s), e.g. /dev/shm/%s (no process mapped them)\n",
           stale.removed.size(), stale.removed.front().c_str());
}

bool Alive(const std::vector<Running>& nodes, const std::string& name) {
  for (const auto& r : nodes)
    if (r.entry->name == name) return !r.status;
  return false;
}

// Notes every node that ended on its own (not `stopping`, the one being asked to stop); true if
// a required one did whose standby (if it has one) is not running either.
bool ReapDead(std::vector<Running>& nodes, const Running* stopping = nullptr) {
  bool required_died = false;
  for (auto& r : nodes) {
    if (r.status || &r == stopping) continue;
    if (auto s = r.process->Poll()) {
      r.status = s;
      Forward(r, std::chrono::milliseconds(0));
      if (r.ended_by_action) {
        Report("launch: node %s ended (%s), as the drill's action asked\n", r.entry->name.c_str(), s->Describe().c_str());
        continue;
      }
      r.died = true;
      Report("launch: node %s died (%s)\n", r.entry->name.c_str(), s->Describe().c_str());
      if (!r.entry->standby.empty() && Alive(nodes, r.entry->standby)) {
        Report("launch: node %s's standby %s carries on\n", r.entry->name.c_str(), r.entry->standby.c_str());
        continue;
      }
      required_died = required_died || r.entry->required;
    }
  }
  return required_died;
}

// Does one drill action; returns its record.
ActionRecord DoAction(std::vector<Running>& nodes, const NodeAction& a, const RealClock& clock, ParticipantIdBlocks& ids) {
  ActionRecord rec{a, 0, 0, {}};
  Running* r = nullptr;
  for (auto& n : nodes)
    if (n.entry->name == a.node) r = &n;
  if (!r) {
    rec.error = "node '" + a.node + "' was not started";
    return rec;
  }
  const bool running = !r->status;
  switch (a.kind) {
    case NodeActionKind::kKill:
    case NodeActionKind::kTerm:
    case NodeActionKind::kStop:
    case NodeActionKind::kCont: {
      if (!running) {
        rec.error = "node '" + a.node + "' is not running";
        return rec;
      }
      if (a.kind == NodeActionKind::kKill || a.kind == NodeActionKind::kTerm) r->ended_by_action = true;
      if (a.kind == NodeActionKind::kTerm) r->process->Signal(SIGCONT);
      rec.system_ns = clock.SystemNowNs();
      r->process->Signal(a.kind == NodeActionKind::kKill   ? SIGKILL
                         : a.kind == NodeActionKind::kTerm ? SIGTERM
                         : a.kind == NodeActionKind::kStop ? SIGSTOP
                                                            : SIGCONT);
      rec.pid = static_cast<int>(r->process->pid());
      return rec;
    }
    case NodeActionKind::kRestart: {
      if (running) {
        r->ended_by_action = true;
        r->process->Signal(SIGKILL);
        for (int i = 0; i < 200 && !r->status; ++i) {
          r->status = r->process->Poll();
          if (!r->status) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        if (!r->status) {
          rec.error = "node '" + a.node + "' did not end on SIGKILL within 1 s";
          return rec;
        }
        Forward(*r, std::chrono::milliseconds(0));
      }
      // The old process's shared-memory ports would swallow the new one's samples.
      RemoveStalePorts();
      rec.system_ns = clock.SystemNowNs();
      SpawnOptions spawn = r->spawn;
      spawn.env.emplace_back("BEATSYNC_PARTICIPANT_ID_BASE", std::to_string(ids.Take(a.node)));
      r->process = ChildProcess::Spawn(spawn);
      r->started_steady_ns = clock.SteadyNowNs();
      r->wrote = false;
      r->hang_reported = false;
      r->status.reset();
      r->died = false;
      r->ended_by_action = false;
      ++r->restarts;
      rec.pid = static_cast<int>(r->process->pid());
      Report("launch: restarted %s (pid %d)\n", r->entry->name.c_str(), rec.pid);
      return rec;
    }
  }
  return rec;
}

// A thread report (DescribeThreads) into `path` when there is one, with its thread table (not
// the long stacks) on stderr; all of it on stderr when there is no path.
void ShowThreadReport(const std::string& text, const std::string& path) {
  if (!path.empty()) std::ofstream(path) << text;
  std::istringstream lines(text);
  int n = 0;
  std::string out;
  for (std::string l; std::getline(lines, l) && (path.empty() || l.rfind("stacks of", 0) != 0);) {
    out += "launch: " + l + "\n";
    if (!path.empty() && ++n > 60) break;
  }
  Report("%s", out.c_str());
}

// Reports a real-time node that has written nothing startup_watch_s after its start, with every
// node's threads, from a thread of its own: reading CPU shares and stacks takes seconds, and
// the launcher meanwhile keeps draining the nodes' pipes (a full pipe would block a node).
void WatchStartups(std::vector<Running>& nodes, const LaunchOptions& options, const RealClock& clock,
                   std::vector<std::jthread>& reports) {
  if (options.startup_watch_s <= 0) return;
  std::vector<WatchedProcess> watched;
  std::string hung;
  const std::int64_t now = clock.SteadyNowNs();
  for (auto& r : nodes) {
    if (r.status) continue;
    WatchedProcess w{r.entry->name, static_cast<int>(r.process->pid()), false};
    if (r.entry->rt_priority > 0 && !r.wrote && !r.hang_reported &&
        now - r.started_steady_ns > SecondsToNs(options.startup_watch_s)) {
      r.hang_reported = true;
      w.stacks = true;
      hung += (hung.empty() ? "" : ", ") + r.entry->name;
    }
    watched.push_back(w);
  }
  if (hung.empty()) return;
  const std::string path = options.diagnostics_dir.empty()
                               ? std::string()
                               : options.diagnostics_dir + "/hang-" + std::to_string(reports.size() + 1) + ".txt";
  Report("launch: %s wrote nothing in %.1f s after its start: it hangs in its start; reading every node's threads%s%s\n",
         hung.c_str(), options.startup_watch_s, path.empty() ? "" : " into ", path.c_str());
  reports.emplace_back([watched, hung, path] {
    ShowThreadReport("what the nodes were doing while " + hung + " hung in its start\n" +
                         DescribeThreads(watched, std::chrono::milliseconds(1000)),
                     path);
  });
}

}  // namespace

const char* NodeActionName(NodeActionKind kind) {
  switch (kind) {
    case NodeActionKind::kKill: return "kill";
    case NodeActionKind::kTerm: return "term";
    case NodeActionKind::kStop: return "stop";
    case NodeActionKind::kCont: return "cont";
    case NodeActionKind::kRestart: return "restart";
  }
  return "?";
}

NodeActionKind ParseNodeActionKind(const std::string& name, const std::string& where) {
  for (NodeActionKind k : {NodeActionKind::kKill, NodeActionKind::kTerm, NodeActionKind::kStop, NodeActionKind::kCont,
                           NodeActionKind::kRestart})
    if (name == NodeActionName(k)) return k;
  throw InputError(where + ": action '" + name + "' must be one of kill, term, stop, cont, restart");
}

NodeAction ParseNodeAction(const std::string& text, const std::string& where) {
  const auto first = text.find(':');
  const auto second = first == std::string::npos ? std::string::npos : text.find(':', first + 1);
  if (second == std::string::npos || second + 1 >= text.size())
    throw InputError(where + " '" + text + "': expected AT_S:ACTION:NODE, e.g. 12.5:kill:controller-primary");
  NodeAction a;
  const std::string at = text.substr(0, first);
  char* end = nullptr;
  a.at_s = std::strtod(at.c_str(), &end);
  if (at.empty() || *end != '\0' || !std::isfinite(a.at_s) || a.at_s < 0)
    throw InputError(where + " '" + text + "': time '" + at + "' is not a run time in seconds >= 0");
  a.kind = ParseNodeActionKind(text.substr(first + 1, second - first - 1), where + " '" + text + "'");
  a.node = text.substr(second + 1);
  return a;
}

std::vector<std::string> LaunchResult::died() const {
  std::vector<std::string> out;
  for (const auto& n : nodes)
    if (n.died) out.push_back(n.name);
  return out;
}

std::pair<std::string, std::vector<std::string>> ParseRoleCommand(const std::string& text, const std::string& where) {
  const auto eq = text.find('=');
  const std::string role = text.substr(0, eq);
  if (eq == std::string::npos || std::find(HostRoles().begin(), HostRoles().end(), role) == HostRoles().end())
    throw InputError(where + ": '" + text + "' is not ROLE=COMMAND with ROLE single-host, imaging-cart or robot-cart");
  std::vector<std::string> words;
  std::istringstream in(text.substr(eq + 1));
  for (std::string w; in >> w;) words.push_back(w);
  if (words.empty()) throw InputError(where + ": '" + text + "': no command after '='");
  return {role, words};
}

std::map<std::string, std::string> RunVariables(const Manifest& manifest,
                                                const std::map<std::string, std::string>& overrides) {
  std::map<std::string, std::string> vars;
  // A later default wins (a cart manifest's over its base's).
  for (const auto& v : manifest.variables) {
    auto [name, value] = ParseAssignment(v, "manifest '" + manifest.name + "' variables");
    vars[name] = std::move(value);
  }
  for (const auto& [k, v] : overrides) vars[k] = v;
  return vars;
}

LaunchResult RunManifest(const Manifest& manifest, const LaunchOptions& options) {
  RealClock clock;
  LaunchResult result;
  std::vector<Running> nodes;
  bool failed = false;

  std::vector<const NodeEntry*> selected;
  for (const auto& n : manifest.nodes)
    if (options.roles.empty() || options.roles.count(n.role)) selected.push_back(&n);
  if (selected.empty()) throw InputError("manifest '" + manifest.name + "' has no node with the requested role(s)");
  for (std::size_t i = 0; i < options.actions.size(); ++i) {
    bool found = false;
    for (const NodeEntry* n : selected) found = found || n->name == options.actions[i].node;
    if (!found)
      throw InputError("action " + std::to_string(i + 1) + " (" + NodeActionName(options.actions[i].kind) + " at " +
                       config::FormatDouble(options.actions[i].at_s) + " s): node '" + options.actions[i].node +
                       "' is not a node this run of manifest '" + manifest.name + "' starts");
  }
  for (const auto& [name, args] : options.extra_args) {
    bool found = false;
    for (const NodeEntry* n : selected) found = found || n->name == name;
    if (!found)
      throw InputError("extra arguments for node '" + name + "': not a node this run of manifest '" + manifest.name + "' starts");
  }
  std::vector<NodeAction> pending = options.actions;
  std::stable_sort(pending.begin(), pending.end(), [](const NodeAction& a, const NodeAction& b) { return a.at_s < b.at_s; });
  std::size_t next_action = 0;
  ParticipantIdBlocks participant_ids;
  std::vector<std::jthread> reports;  // hang reports under way (WatchStartups); joined however the run ends

  // Shared-memory ports a killed participant left behind would swallow a new node's samples.
  RemoveStalePorts();

  // The run's time origin, shared by every node through the environment and ${RUN_EPOCH_NS}.
  const std::int64_t launch_steady = clock.SteadyNowNs();
  const std::int64_t now_ns = clock.SystemNowNs();
  result.epoch_ns = options.epoch_ns > 0 ? options.epoch_ns : now_ns + SecondsToNs(manifest.epoch_delay_s);
  auto vars = RunVariables(manifest, options.vars);
  vars["RUN_EPOCH_NS"] = std::to_string(result.epoch_ns);
  setenv("BEATSYNC_RUN_EPOCH_NS", vars["RUN_EPOCH_NS"].c_str(), 1);

  std::vector<SpawnOptions> spawn;
  for (const NodeEntry* n : selected) {
    SpawnOptions opts;
    opts.executable = FindExecutable(n->executable, options.bin_dir);
    if (opts.executable.empty())
      throw InputError("manifest '" + manifest.name + "': node '" + n->name + "': executable '" + n->executable +
                       "' not found next to the launcher, in --bin-dir or in PATH");
    for (const auto& a : n->args)
      opts.args.push_back(ExpandVariables(a, vars, "manifest '" + manifest.name + "': node '" + n->name + "'"));
    if (n->pass_name) {
      opts.args.push_back("--name");
      opts.args.push_back(n->name);
    }
    if (n->rt_priority > 0) {
      opts.args.push_back("--rt-priority");
      opts.args.push_back(std::to_string(n->rt_priority));
    }
    if (auto it = options.extra_args.find(n->name); it != options.extra_args.end())
      opts.args.insert(opts.args.end(), it->second.begin(), it->second.end());
    // The node ends with this launcher (StartNode: SIGTERM when its parent dies).
    opts.env.emplace_back("BEATSYNC_LAUNCHER_PID", std::to_string(getpid()));
    for (const auto& e : n->environment)
      opts.env.push_back(ParseAssignment(
          ExpandVariables(e, vars, "manifest '" + manifest.name + "': node '" + n->name + "' environment"),
          "manifest '" + manifest.name + "': node '" + n->name + "' environment"));
    if (auto it = options.role_command.find(n->role); it != options.role_command.end() && !it->second.empty()) {
      const std::string wrapper = FindExecutable(it->second.front(), options.bin_dir);
      if (wrapper.empty())
        throw InputError("the command for role " + n->role + ": '" + it->second.front() + "' not found (a path, or in PATH)");
      std::vector<std::string> args(it->second.begin() + 1, it->second.end());
      args.push_back(opts.executable);
      args.insert(args.end(), opts.args.begin(), opts.args.end());
      opts.executable = wrapper;
      opts.args = std::move(args);
    }
    spawn.push_back(std::move(opts));
  }

  Report("launch: starting %s (%zu nodes)\n", manifest.name.c_str(), selected.size());
  for (std::size_t i = 0; i < selected.size(); ++i) {
    const NodeEntry* n = selected[i];
    if (Shutdown::Requested()) break;
    if (n->start_delay_s > 0) {
      const std::int64_t until = clock.SteadyNowNs() + SecondsToNs(n->start_delay_s);
      while (!Shutdown::Requested() && clock.SteadyNowNs() < until) PumpOutput(nodes, std::chrono::milliseconds(20));
    }
    Running r{n, spawn[i], ChildProcess::Spawn(spawn[i]), std::nullopt, false, false, 0, {}, clock.SteadyNowNs()};
    Report("launch: started %s (pid %d)\n", n->name.c_str(), static_cast<int>(r.process->pid()));
    nodes.push_back(std::move(r));
  }

  const std::int64_t epoch_steady = launch_steady + (result.epoch_ns - now_ns);
  const std::int64_t end = options.duration_s > 0 ? epoch_steady + SecondsToNs(options.duration_s) : INT64_MAX;
  while (!Shutdown::Requested() && clock.SteadyNowNs() < end) {
    // Wake for the next action on time (the record keeps when it was done).
    std::int64_t wait_ns = SecondsToNs(0.05);
    if (next_action < pending.size())
      wait_ns = std::clamp<std::int64_t>(epoch_steady + SecondsToNs(pending[next_action].at_s) - clock.SteadyNowNs(), 0, wait_ns);
    PumpOutput(nodes, std::chrono::milliseconds(wait_ns / 1000000));
    while (next_action < pending.size() && clock.SteadyNowNs() >= epoch_steady + SecondsToNs(pending[next_action].at_s)) {
      ActionRecord rec = DoAction(nodes, pending[next_action], clock, participant_ids);
      if (rec.error.empty())
        Report("launch: t = %.3f s: %s %s (pid %d)\n", NsToSeconds(rec.system_ns - result.epoch_ns),
               NodeActionName(rec.action.kind), rec.action.node.c_str(), rec.pid);
      else
        Report("launch: action %s %s at %.3f s not done: %s\n", NodeActionName(rec.action.kind), rec.action.node.c_str(),
               rec.action.at_s, rec.error.c_str());
      result.actions.push_back(std::move(rec));
      ++next_action;
    }
    if (ReapDead(nodes)) {
      failed = true;
      Report("launch: a required node died; stopping %s\n", manifest.name.c_str());
      break;
    }
    WatchStartups(nodes, options, clock, reports);
  }
  result.stop_ns = clock.SystemNowNs();

  // Stop in reverse start order, one at a time: consumers (the recorder, the safety monitor)
  // end before their producers, so nothing they watch vanishes under them mid-run.
  const std::int64_t grace_ns = SecondsToNs(manifest.stop_grace_s);
  bool killed_any = false;
  for (auto it = nodes.rbegin(); it != nodes.rend(); ++it) {
    if (it->status) continue;
    it->process->Signal(SIGCONT);
    it->process->Signal(SIGTERM);
    const std::int64_t deadline = clock.SteadyNowNs() + grace_ns;
    while (!it->status && clock.SteadyNowNs() < deadline) {
      PumpOutput(nodes, std::chrono::milliseconds(10));
      it->status = it->process->Poll();
      if (ReapDead(nodes, &*it)) failed = true;
    }
    if (!it->status) {
      // Where it hangs, before the SIGKILL takes it away.
      const std::string path =
          options.diagnostics_dir.empty() ? std::string() : options.diagnostics_dir + "/stop-hang-" + it->entry->name + ".txt";
      char grace[32];
      std::snprintf(grace, sizeof grace, "%.1f", manifest.stop_grace_s);
      ShowThreadReport(it->entry->name + " did not stop within " + grace + " s of SIGTERM\n" +
                           DescribeThreads({{it->entry->name, static_cast<int>(it->process->pid()), true}},
                                           std::chrono::milliseconds(200)),
                       path);
      Report("launch: node %s did not stop within the grace period; its threads and stacks %s%s; SIGKILL\n",
             it->entry->name.c_str(), path.empty() ? "on stderr" : "in ", path.c_str());
      it->status = it->process->Stop(std::chrono::milliseconds(0));
      killed_any = true;
      failed = true;
    }
  }
  for (auto& t : reports) t.join();
  // Drain what the nodes wrote before they ended (bounded: a grandchild may hold a pipe open).
  for (auto& r : nodes)
    for (int i = 0; i < 50 && !r.process->OutputClosed(); ++i) Forward(r, std::chrono::milliseconds(20));

  std::fprintf(stderr, "launch: %-28s %-8s %s\n", "node", "pid", "ended");
  for (auto& r : nodes) {
    NodeOutcome o;
    o.name = r.entry->name;
    o.pid = static_cast<int>(r.process->pid());
    o.required = r.entry->required;
    o.died = r.died;
    o.restarts = r.restarts;
    o.clean = !r.died && !r.ended_by_action && r.status && r.status->Success();
    o.ended = r.status ? r.status->Describe() : "?";
    if (!o.clean) o.last_stderr.assign(r.last_stderr.begin(), r.last_stderr.end());
    if (r.status && !r.status->exited && r.status->signal == SIGKILL) killed_any = true;
    if (!o.clean && !r.died && !r.ended_by_action && r.entry->required) failed = true;
    std::fprintf(stderr, "launch: %-28s %-8d %s%s\n", o.name.c_str(), o.pid, o.ended.c_str(),
                 r.died ? " (died while running)" : "");
    result.nodes.push_back(o);
  }
  for (const NodeOutcome& o : result.nodes) {
    if (o.clean) continue;
    if (o.last_stderr.empty()) {
      std::fprintf(stderr, "launch: %s ended %s and wrote nothing on stderr\n", o.name.c_str(), o.ended.c_str());
      continue;
    }
    std::fprintf(stderr, "launch: %s ended %s; its last %zu stderr line(s):\n", o.name.c_str(), o.ended.c_str(),
                 o.last_stderr.size());
    for (const auto& line : o.last_stderr) std::fprintf(stderr, "launch:   [%s] %s\n", o.name.c_str(), line.c_str());
  }
  if (killed_any) {
    // A SIGKILLed Fast DDS process leaves its shared-memory segments behind.
    if (std::system("fastdds shm clean >/dev/null 2>&1") != 0) Report("launch: 'fastdds shm clean' failed\n");
    RemoveStalePorts();
  }
  std::fflush(stderr);
  result.exit_code = failed ? 1 : 0;
  return result;
}

}  // namespace beatsync::launch
