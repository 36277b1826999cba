// The participant options of a test's own DDS participant: config/dds's profiles, the test's
// domain (each test its own, so that tests running at once never meet) and a name.
#pragma once

#include <string>

#include "beatsync/common/dds/participant.hpp"
#include "test_support.hpp"

namespace beatsync::testing {

// `profile` empty: the profiles' default.
inline dds::ParticipantOptions TestParticipantOptions(int domain, const std::string& name, const std::string& profile = "") {
  dds::ParticipantOptions o;
  o.profiles_dir = ConfigDir() + "/dds";
  if (!profile.empty()) o.profile = profile;
  o.domain = domain;
  o.name = name;
  return o;
}

}  // namespace beatsync::testing
