#pragma once

#include <mutex>

namespace beatsync::dds {

// Fast DDS 2.9's XML profile manager is a set of process-wide maps with no lock of its own:
// loading a file inserts into them while creating a participant or an endpoint from a profile
// reads them. Participants created on several threads at once (the tests', a node's second
// participant) take this lock around every use of the profile manager.
std::mutex& ProfileManagerMutex();

}  // namespace beatsync::dds
