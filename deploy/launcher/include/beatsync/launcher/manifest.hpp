// A deployment manifest: which node processes run, with what arguments, on which cart.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "beatsync/common/config.hpp"

namespace beatsync::launch {

// The host roles a node may have: single-host, imaging-cart, robot-cart.
const std::vector<std::string>& HostRoles();

struct NodeEntry {
  std::string name;                // prefix of its output lines, and its --name
  std::string executable;          // program name (found next to the launcher, then in PATH) or path
  std::vector<std::string> args;   // arguments, after the executable
  std::string role = "single-host";  // host role: single-host, imaging-cart, robot-cart
  double start_delay_s = 0.0;      // wait this long after the previous node started
  bool required = true;            // its death fails the run
  std::string standby;             // a node that takes over its work: while that one runs, its death does not end the run
  bool pass_name = true;           // append --name <name>
  int rt_priority = 0;             // > 0: append --rt-priority N (SCHED_FIFO for the node's threads)
  std::vector<std::string> environment;  // NAME=value set for the node (${NAME} expanded), after the manifest's

  static void Describe(config::Schema<NodeEntry>& s);
};

struct Manifest {
  std::string name;
  std::string description;
  // Another manifest (a path from this file's folder) whose variables, nodes and timing (unless
  // set here) this one takes (LoadManifest): a cart's manifest is the system's with the cart's
  // roles and environment.
  std::string base;
  std::vector<std::string> roles;        // only the nodes of these host roles (empty: all)
  std::vector<std::string> environment;  // NAME=value set for every node (${NAME} expanded)
  double stop_grace_s = 5.0;       // SIGTERM, then SIGKILL after this long (per node)
  // false: every node (its base's too) at normal scheduling, whatever its rt_priority.
  bool real_time = true;
  // The run's time origin (BEATSYNC_RUN_EPOCH_NS, ${RUN_EPOCH_NS}) is this long after the
  // launch: time for every node to start and discover the others before the streams begin.
  double epoch_delay_s = 0.0;
  // Defaults of the ${NAME} variables its arguments use, as NAME=value; --var overrides them.
  std::vector<std::string> variables;
  std::vector<NodeEntry> nodes;

  static void Describe(config::Schema<Manifest>& s);
};

// Loads a manifest file and resolves it: its base's variables then its own, its own nodes
// then its base's (its own start first and stop last), those of its roles, each with the
// manifest's environment before its own; the result has no base, no roles and no manifest
// environment left. Throws config::ConfigError
// naming the file and key (a base that does not load, a role with no node, a bad NAME=value).
Manifest LoadManifest(const std::string& path);

// Several resolved manifests run as one (the two carts of a two-cart run on one machine): the
// nodes in order, the variables in order (a later value wins), the longest epoch delay and
// grace. Throws InputError naming a node that two of them start.
Manifest CombineManifests(const std::vector<Manifest>& manifests);
// LoadManifest of each path, combined.
Manifest LoadManifests(const std::vector<std::string>& paths);

// Replaces every ${NAME} in `text` by its value; throws InputError naming `where` and the
// variable if it has none.
std::string ExpandVariables(const std::string& text, const std::map<std::string, std::string>& values,
                            const std::string& where);

// NAME=value -> (NAME, value); throws InputError naming `where` if malformed.
std::pair<std::string, std::string> ParseAssignment(const std::string& text, const std::string& where);

}  // namespace beatsync::launch
