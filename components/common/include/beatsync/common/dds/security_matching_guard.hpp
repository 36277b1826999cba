#pragma once
// A workaround for a data race in Fast DDS 2.9.1's DDS-Security (Debian 12's library).
//
// Its SecurityManager matches a newly discovered participant's authentication endpoints
// (match_builtin_endpoints) and, once authenticated, its key-exchange endpoints
// (match_builtin_key_exchange_endpoints) by filling one of four proxy objects that are members
// of the SecurityManager, with no lock. Two remote participants handled at once on two of the
// participant's receive threads (the multicast one and a unicast one, at start-up) overwrite
// each other's proxy: one of them is never matched, the handshake with it never completes, and
// no topic between the two ever flows, for the whole run and with nothing logged
// (docs/results.md, "Security"). Upstream replaced the members with pools in 2.9.2
// (eProsima/Fast-DDS pull request 3373).
//
// The library calls both functions through its procedure linkage table, so a definition of the
// same symbol exported from the executable takes their place (beatsync_dds exports it from
// every program that links it: components/common/CMakeLists.txt). Ours serialises the calls of
// each function and runs the library's own, found with dlsym(RTLD_NEXT).
#include <cstdint>
#include <string>

namespace beatsync::dds {

struct SecurityMatchingGuardStatus {
  bool installed = false;             // the library's calls reach our definitions
  std::uint64_t builtin_calls = 0;    // match_builtin_endpoints calls serialised so far
  std::uint64_t key_exchange_calls = 0;  // match_builtin_key_exchange_endpoints calls so far
  std::string problem;                // why it is not installed (empty when it is)
};

// Whether the guard is in place in this process, and how often it ran.
SecurityMatchingGuardStatus SecurityMatchingGuard();

}  // namespace beatsync::dds
