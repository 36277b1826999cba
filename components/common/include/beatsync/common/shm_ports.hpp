// Fast DDS's shared-memory port segments that nothing uses any more. Fast DDS 2.9 keeps each
// participant's port in /dev/shm/fastrtps_port<N> (with the named mutex sem.fastrtps_port<N>_mutex).
// `fastdds shm clean` finds dead ports through their lock files and misses a segment whose
// lock files are gone. A new participant that gets the same port number opens that segment,
// its healthy check fails a second later and it re-creates the port, while a writer that had
// opened the stale one keeps writing into it: the participant then receives nothing. In one
// 30 s run after a killed one, the motion predictor got 0 measurements and 0 ECG waves.
#pragma once

#include <string>
#include <vector>

namespace beatsync {

struct StaleShmPorts {
  std::vector<std::string> removed;  // segment names removed (their mutexes and lock files with them)
  std::string not_checked;           // why nothing was looked at ("": looked)
};

// Removes every fastrtps_port<N> segment of DDS domain `domain` (every domain: -1) in `shm_dir`
// that no process maps (per /proc/*/maps), with its named mutex and lock files. A process whose
// maps cannot be read (this host's init; another user's, without privilege) counts as mapping
// none: run it as the user that runs the participants.
StaleShmPorts RemoveStaleShmPorts(int domain = -1, const std::string& shm_dir = "/dev/shm",
                                  const std::string& proc_dir = "/proc");

}  // namespace beatsync
