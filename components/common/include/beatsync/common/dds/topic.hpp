// A topic as the registry declares it (beatsync/idl/topics.hpp): its name, which is also the
// name of its QoS profiles in config/dds/, its IDL type, who writes and who reads it. Typed on
// the PubSubType, so a Writer or Reader made from it cannot get the type wrong.
#pragma once

#include <string>

namespace beatsync::dds {

template <typename PubSubT>
struct Topic {
  using PubSub = PubSubT;
  const char* name;         // e.g. "robot/state"; the default data_writer/data_reader profile too
  const char* type;         // IDL type, beatsync::idl::
  const char* publishers;   // the nodes that write it
  const char* subscribers;  // the nodes that read it
};

}  // namespace beatsync::dds
