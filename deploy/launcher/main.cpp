// beatsync-launch MANIFEST...: starts the manifest's node processes in order, forwards their
// output prefixed with the node's name, stops them all cleanly on Ctrl-C/SIGTERM or after
// --duration, and reports any node that died. Exit code 0 only if no node died. Several
// manifests run as one (the two carts on one machine, each role under its --role-command).
#include "beatsync/common/node.hpp"
#include "beatsync/launcher/launcher.hpp"

int main(int argc, char** argv) {
  using namespace beatsync;
  CLI::App app{"beatsync-launch: run the node processes of a deployment manifest"};
  std::vector<std::string> manifest_paths;
  std::vector<std::string> roles, sets, vars, actions, role_commands;
  launch::LaunchOptions options;
  app.add_option("manifest", manifest_paths, "Manifest YAML (deploy/manifests/*.yaml); several run as one")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--role", roles, "Only start nodes of this host role (repeatable)")
      ->check(CLI::IsMember(launch::HostRoles()));
  app.add_option("--duration", options.duration_s, "Stop everything this many seconds after the run's epoch (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--bin-dir", options.bin_dir, "Where the node executables are (default: next to beatsync-launch)");
  app.add_option("--set", sets, "Override a manifest field: path.to.key=value");
  app.add_option("--action", actions,
                 "A timed action on a node, AT_S:ACTION:NODE with ACTION kill, term, stop, cont or restart, e.g. "
                 "12.5:kill:controller-primary (repeatable)");
  app.add_option("--epoch-ns", options.epoch_ns,
                 "The run's time origin, system clock ns since 1970 (default: now plus the manifest's epoch_delay_s); "
                 "give both carts' launchers the same")
      ->check(CLI::PositiveNumber);
  app.add_option("--role-command", role_commands,
                 "ROLE=COMMAND: start every node of ROLE under COMMAND (words split at spaces; it must exec the node), "
                 "e.g. imaging-cart='deploy/netns/two-carts.sh exec imaging' (repeatable)");
  app.add_option("--var", vars, "Set a ${NAME} variable of the manifest's arguments: NAME=value (repeatable)");
  return RunProgram("beatsync-launch", app, [&] {
    app.parse(argc, argv);
    Shutdown::Install();
    launch::Manifest m = launch::LoadManifests(manifest_paths);
    for (const auto& s : sets) config::ApplyOverride(m, s);
    for (const auto& rc : role_commands) options.role_command.insert(launch::ParseRoleCommand(rc, "--role-command"));
    options.roles.insert(roles.begin(), roles.end());
    for (const auto& v : vars) options.vars.insert(launch::ParseAssignment(v, "--var"));
    for (const auto& a : actions) options.actions.push_back(launch::ParseNodeAction(a, "--action"));
    return launch::RunManifest(m, options).exit_code;
  });
}
