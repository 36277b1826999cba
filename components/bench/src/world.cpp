#include "beatsync/bench/world.hpp"

#include <algorithm>
#include <cmath>

#include "beatsync/ecg_detector/detector.hpp"

namespace beatsync::bench {

World::World(const sim::Scenario& s, const system::SystemConfig& sys) : scenario(s), system(sys), heart(s) {
  sim::EcgSynthesizer ecg(scenario, heart);
  ecg::EcgDetector detector(scenario.ecg.sample_rate_hz);
  // Run the detector over the ECG in the blocks the live system would publish.
  const std::size_t block = std::max<std::size_t>(1, static_cast<std::size_t>(scenario.ecg.block_s * scenario.ecg.sample_rate_hz));
  const std::size_t total = static_cast<std::size_t>(scenario.duration_s * scenario.ecg.sample_rate_hz);
  for (std::size_t done = 0; done < total; done += block) {
    const std::size_t n = std::min(block, total - done);
    const double t0 = ecg.SampleTime(ecg.next_index());
    const auto samples = ecg.Next(n);
    detector.Push(samples.data(), samples.size(), t0, &waves);
  }
  std::stable_sort(waves.begin(), waves.end(),
                   [](const EcgWaveEvent& a, const EcgWaveEvent& b) { return a.detected_s < b.detected_s; });
  sim::SensorModel sensor(scenario.sensor, scenario.seed);
  while (sensor.AcquisitionTime(sensor.next_frame()) < scenario.duration_s) {
    const double t = sensor.AcquisitionTime(sensor.next_frame());
    poi_measurements.push_back(sensor.MeasureNext(heart.PoiMm(t)));
  }
  std::stable_sort(poi_measurements.begin(), poi_measurements.end(),
                   [](const sim::SensorSample& a, const sim::SensorSample& b) { return a.t_available_s < b.t_available_s; });
}

World LoadWorld(const sim::Scenario& scenario, const std::string& config_dir, const std::vector<std::string>& system_sets) {
  const system::SystemConfig sys = system::LoadSystem(scenario.system, config_dir, system_sets);
  if (!(sys.loop.tracking_start_s < scenario.duration_s))
    throw InputError("scenario '" + scenario.name + "': duration_s " + config::FormatDouble(scenario.duration_s) +
                     " s must exceed its system's loop.tracking_start_s (" + config::FormatDouble(sys.loop.tracking_start_s) + " s)");
  return World(scenario, sys);
}

std::vector<system::MethodConfig> OwnMethods(const World& world, const std::string& config_dir) {
  std::vector<system::MethodConfig> out;
  const auto& names = world.scenario.bench_methods;
  if (names.empty()) out.push_back(system::LoadMethod(world.system.method, config_dir));
  for (const auto& n : names) out.push_back(system::LoadMethod(n, config_dir));
  return out;
}

}  // namespace beatsync::bench
