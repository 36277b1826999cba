// The scenario options of beatsync-simulator, the one live node that reads the simulated world
// (--scenario, --seed, --scenario-duration, --scenario-set). The loop's nodes read a system
// instead (beatsync/system/options.hpp).
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "beatsync/simulator/scenario.hpp"

namespace beatsync::sim {

struct ScenarioOptions {
  std::string scenario;            // --scenario NAME|FILE
  std::int64_t seed = -1;          // --seed (overrides the scenario's)
  double duration_s = 0;           // --scenario-duration (overrides the scenario's)
  std::vector<std::string> sets;   // --scenario-set path=value

  void Add(CLI::App& app, bool required) {
    auto* o = app.add_option("--scenario", scenario, "Scenario name (config/scenarios/NAME.yaml) or YAML file");
    if (required) o->required();
    app.add_option("--seed", seed, "Random seed (overrides the scenario's)")->check(CLI::NonNegativeNumber);
    app.add_option("--scenario-duration", duration_s, "Scenario duration, s (overrides the scenario's)")
        ->check(CLI::PositiveNumber);
    app.add_option("--scenario-set", sets, "Override one scenario field: path.to.field=value (repeatable)");
  }
  bool given() const { return !scenario.empty(); }
  Scenario Load(const std::string& config_dir) const {
    std::vector<std::string> all = sets;
    if (duration_s > 0) all.push_back("duration_s=" + std::to_string(duration_s));
    return LoadScenario(scenario, config_dir, all, seed);
  }
};

}  // namespace beatsync::sim
