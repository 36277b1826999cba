// The one way a node joins the DDS domain: a participant whose QoS, transports and discovery
// come from the Fast DDS XML profiles in config/dds/, never from C++.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include "beatsync/common/error.hpp"
#include "beatsync/common/node.hpp"

namespace beatsync::dds {

// A participant, topic or endpoint that cannot be made as configured (profile missing, ...).
class DdsError : public InputError {
 public:
  using InputError::InputError;
};

struct ParticipantOptions {
  // Folder of Fast DDS XML profile files; every *.xml in it is loaded.
  std::string profiles_dir;
  // Participant profile (transports, discovery): "single_host", "imaging_cart", "robot_cart".
  std::string profile = "single_host";
  // DDS domain id (0..kMaxDdsDomain); tests run on their own domains.
  int domain = 0;
  // Participant name as other participants see it, e.g. "controller.primary".
  std::string name;
  // A keystore (deploy/security/make-keystore.sh): the participant authenticates as `identity`
  // and its access, encryption and signing follow the keystore's permissions and governance.
  // Empty: an open participant.
  std::string security_dir;
  // Its identity in the keystore (empty: `name`); a node's second participant keeps the node's.
  std::string identity;
  // Keep the names of the participants it discovers (ParticipantName; the robot and the safety
  // monitor check robot/command's writers by them). With this or security_dir the participant
  // has a listener of its own; without either, none (as before either existed: a node whose
  // participant has none has never hung at stop).
  bool track_participant_names = false;
};

// What the DDS-Security plugins refused: a participant whose authentication failed (no or an
// invalid, expired or revoked certificate, or permissions not signed by the permissions CA).
struct SecurityEvent {
  std::int64_t system_ns = 0;  // when the refusal was reported (system clock)
  std::string what;            // e.g. "authentication of participant 01.0f....: refused"
};

// The participant a node's command line asks for (--config-dir, --dds-profile, --domain, --name).
ParticipantOptions ParticipantOptionsFor(const NodeOptions& node);

// Loads every *.xml in `dir` into the Fast DDS profile manager (once per file per process).
// Throws DdsError naming the file that does not parse.
void LoadProfiles(const std::string& dir);
// The deadline of the data_reader profile `profile` in the XML profiles of `dir`, s (nullopt:
// no such profile, or no deadline).
std::optional<double> ReaderProfileDeadlineS(const std::string& dir, const std::string& profile);

class Participant {
 public:
  static std::unique_ptr<Participant> Create(const ParticipantOptions& options);
  ~Participant();
  // Called (on Fast DDS's thread) for every refusal from now on; each is also logged.
  void OnSecurityEvent(std::function<void(const SecurityEvent&)> callback);
  // Refused authentications reported since the participant was created (a refused participant
  // retries every second; each participant is logged and called back once).
  int security_events() const;
  // Remote participants authenticated and not since removed (0 for an open participant).
  int authenticated_participants() const;
  bool secure() const { return !options_.security_dir.empty(); }
  // The name of the discovered participant with this GUID prefix (12 bytes), empty if unknown
  // (always, unless track_participant_names).
  std::string ParticipantName(const std::array<std::uint8_t, 12>& guid_prefix) const;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* raw() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  const ParticipantOptions& options() const { return options_; }

  // The topic `name` with data type PubSubT, registering the type on first use.
  // Throws DdsError if the topic exists with another type.
  template <typename PubSubT>
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& name) {
    eprosima::fastdds::dds::TypeSupport type(new PubSubT());
    return GetTopicImpl(name, type);
  }

 private:
  explicit Participant(ParticipantOptions options);
  eprosima::fastdds::dds::Topic* GetTopicImpl(const std::string& name,
                                              eprosima::fastdds::dds::TypeSupport type);

  class Events;
  ParticipantOptions options_;
  std::unique_ptr<Events> events_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace beatsync::dds
