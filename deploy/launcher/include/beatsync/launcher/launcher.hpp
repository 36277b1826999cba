// Running a manifest: start its nodes in order, forward their output with a name prefix,
// stop them in reverse order (each given its grace period) on Ctrl-C/SIGTERM or after the
// duration, and report every node that died.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "beatsync/launcher/manifest.hpp"

namespace beatsync::launch {

// What a drill does to a node at a run time (beatsync-drill).
enum class NodeActionKind {
  kKill,     // SIGKILL
  kTerm,     // SIGTERM (a clean stop)
  kStop,     // SIGSTOP (frozen until kCont)
  kCont,     // SIGCONT
  kRestart,  // start it again with its arguments (SIGKILL first if it still runs)
};
const char* NodeActionName(NodeActionKind kind);
// "kill" -> kKill, ...; throws InputError naming `where` and the allowed names.
NodeActionKind ParseNodeActionKind(const std::string& name, const std::string& where);

struct NodeAction {
  double at_s = 0;  // run time (from the epoch)
  std::string node;
  NodeActionKind kind = NodeActionKind::kKill;
};

// "AT_S:ACTION:NODE" (12.5:kill:controller-primary); throws InputError naming `where`.
NodeAction ParseNodeAction(const std::string& text, const std::string& where);

// An action as it was done.
struct ActionRecord {
  NodeAction action;
  std::int64_t system_ns = 0;  // when the signal went (or the new process started)
  int pid = 0;                 // the process it went to (for a restart, the new one)
  std::string error;           // why it could not be done (empty: done)
};

// "imaging-cart=two-carts.sh exec imaging" -> ("imaging-cart", {"two-carts.sh", "exec", "imaging"});
// throws InputError naming `where` for an unknown role or an empty command.
std::pair<std::string, std::vector<std::string>> ParseRoleCommand(const std::string& text, const std::string& where);

struct LaunchOptions {
  std::set<std::string> roles;              // only nodes of these roles (empty: all)
  double duration_s = 0;                    // run this long after the epoch (0: until Ctrl-C)
  std::string bin_dir;                      // where the executables are (empty: next to this program)
  std::map<std::string, std::string> vars;  // ${NAME} values over the manifest's defaults
  // Timed actions on nodes, in any order (a drill's script). A node an action ended does not
  // end the run.
  std::vector<NodeAction> actions;
  // Arguments appended to a node's command line (a drill's --faults FILE), by node name; a
  // restart starts it with them too. An unknown node name is an InputError.
  std::map<std::string, std::vector<std::string>> extra_args;
  // The run's time origin, system clock ns (0: the launch plus the manifest's epoch_delay_s).
  // Launchers on two carts given the same one share the run's time.
  std::int64_t epoch_ns = 0;
  // A command each node of a role runs under, by role, e.g. {"imaging-cart", {"two-carts.sh",
  // "exec", "imaging"}}: the node's executable and arguments follow it. The command must
  // exec the node (its pid is the one signalled).
  std::map<std::string, std::vector<std::string>> role_command;
  // A real-time node logs its scheduling first thing; one that has written nothing this long
  // after it started hangs in its start: every node's threads (state, priority, CPU share) and
  // that node's stacks are reported, on stderr and in diagnostics_dir (0: never).
  double startup_watch_s = 8.0;
  std::string diagnostics_dir;  // where such a report goes as a file too (empty: stderr only)
};

struct NodeOutcome {
  std::string name;
  int pid = 0;
  bool required = true;
  bool died = false;          // ended on its own before it was asked to stop (an action's kill is not a death)
  int restarts = 0;           // started again by an action
  bool clean = false;         // stopped when asked, exit code 0
  std::string ended;          // how it ended, e.g. "exit 0", "signal 9"
  std::vector<std::string> last_stderr;  // if not clean: its newest stderr lines (a crash's message)
};

struct LaunchResult {
  int exit_code = 0;                 // 0 only if no required node died or failed to stop
  std::int64_t epoch_ns = 0;         // the run's time origin (system clock)
  std::int64_t stop_ns = 0;          // when stopping began (system clock)
  std::vector<NodeOutcome> nodes;
  std::vector<ActionRecord> actions;  // the actions done, in the order done
  std::vector<std::string> died() const;  // names of the nodes that died while running
};

// The ${NAME} values a run sees: the manifest's defaults, then `overrides`, then the
// built-ins RUN_EPOCH_NS.
std::map<std::string, std::string> RunVariables(const Manifest& manifest, const std::map<std::string, std::string>& overrides);

// Runs the manifest to the end. Throws InputError for a manifest that cannot run (an
// executable not found, a variable without a value, no node of the requested roles).
LaunchResult RunManifest(const Manifest& manifest, const LaunchOptions& options);

}  // namespace beatsync::launch
