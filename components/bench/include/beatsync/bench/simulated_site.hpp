// What the live nodes of a simulated run are told of the simulated site, as a real site's
// operator would configure them: where the simulated tool starts (the robot's sim backend), the
// simulated scanner's calibration (imaging) and the scripted surgeon (haptic master), written
// as files into the run's folder, and the system and method the loop runs. Returned as the
// variables of deploy/manifests/single-host.yaml; the nodes themselves never read a scenario.
#pragma once

#include <map>
#include <string>

#include "beatsync/bench/track.hpp"
#include "beatsync/simulator/scenario.hpp"

namespace beatsync::bench {

// `method`: a method file name (empty: the system's). Writes <dir>/surgeon.yaml and
// <dir>/scanner-calibration.yaml. Throws InputError if they cannot be written.
std::map<std::string, std::string> SimulatedSiteVars(const sim::Scenario& scenario, const std::string& config_dir,
                                                     const std::string& method, const std::string& dir);

// The bench's closed loop on the scenario the live run simulates, with the method file it runs
// (a file name or path): the reference a live run's tracking error is compared with.
TrackTrace RunTrackLikeTheLiveRun(const sim::Scenario& scenario, const std::string& config_dir, const std::string& method_file);

}  // namespace beatsync::bench
