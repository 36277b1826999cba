// The simulated world of one scenario run, shared by every bench mode: heart truth, the
// sensor's delayed measurements, and the ECG waves our detector finds in the simulated ECG.
#pragma once

#include <memory>
#include <vector>

#include "beatsync/common/ecg_wave.hpp"
#include "beatsync/simulator/ecg.hpp"
#include "beatsync/simulator/heart.hpp"
#include "beatsync/simulator/scenario.hpp"
#include "beatsync/simulator/sensor.hpp"
#include "beatsync/system/method.hpp"
#include "beatsync/system/system.hpp"

namespace beatsync::bench {

struct World {
  // `system` is the system the scenario runs under (LoadSystem(scenario.system, ...), perhaps
  // with overrides): the loop and the nominal sensor timing every row runs with.
  World(const sim::Scenario& scenario, const system::SystemConfig& system);
  sim::Scenario scenario;
  system::SystemConfig system;
  sim::HeartSimulator heart;
  // Detected waves (P, QRS, T) with their detection times, in detection order.
  std::vector<EcgWaveEvent> waves;
  // Registered POI measurements (Approach 1), in order of availability.
  std::vector<sim::SensorSample> poi_measurements;
};

// The scenario's world under the system it names (config_dir: the root of config/).
World LoadWorld(const sim::Scenario& scenario, const std::string& config_dir,
                const std::vector<std::string>& system_sets = {});

// The method files of the bench's own rows: the scenario's bench_methods, or the system's method.
std::vector<system::MethodConfig> OwnMethods(const World& world, const std::string& config_dir);

// The estimator configurations the bench compares for a scenario, with their row names and
// whether they are a paper's method.
struct MethodSpec {
  std::string label;
  bool paper_method;
  std::string paper_ref;  // e.g. "paper 001 Table III"
};

}  // namespace beatsync::bench
