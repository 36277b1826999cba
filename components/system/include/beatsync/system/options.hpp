// The command-line options of the nodes that run in a system (robot, controllers, predictor,
// haptic master): --system NAME|FILE and --system-set, and for the method's nodes --method
// NAME|FILE and --method-set. Every node of one deployment gets the same --system.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "beatsync/system/system.hpp"

namespace beatsync::system {

struct SystemOptions {
  std::string system;              // --system NAME|FILE (config/system/NAME.yaml)
  std::vector<std::string> sets;   // --system-set path=value

  void Add(CLI::App& app, bool required) {
    auto* o = app.add_option("--system", system, "System the node runs in: config/system/NAME.yaml or a YAML file");
    if (required) o->required();
    app.add_option("--system-set", sets, "Override one field of the system: path.to.field=value (repeatable)");
  }
  bool given() const { return !system.empty(); }
  std::optional<SystemConfig> LoadIfGiven(const std::string& config_dir) const {
    if (!given()) return std::nullopt;
    return LoadSystem(system, config_dir, sets);
  }
};

struct MethodOptions {
  std::string method;              // --method NAME|FILE (empty: the system's method)
  std::vector<std::string> sets;   // --method-set path=value

  void Add(CLI::App& app) {
    app.add_option("--method", method, "Method file: config/methods/NAME.yaml or a YAML file (default: the system's)");
    app.add_option("--method-set", sets, "Override one field of the method: path.to.field=value (repeatable)");
  }
  // The method file to load in `system`.
  std::string NameIn(const SystemConfig& system) const { return method.empty() ? system.method : method; }
};

}  // namespace beatsync::system
