#include "beatsync/common/dds/participant.hpp"

#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "beatsync/common/clock.hpp"
#include "beatsync/common/dds/security_matching_guard.hpp"
#include "beatsync/common/dds/security_session_keys.hpp"
#include "profiles_lock.hpp"

namespace beatsync::dds {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastrtps::types::ReturnCode_t;

std::mutex& ProfileManagerMutex() {
  static std::mutex mutex;
  return mutex;
}

namespace {
// LoadProfiles with ProfileManagerMutex() held.
void LoadProfilesLocked(const std::string& dir);
}  // namespace

ParticipantOptions ParticipantOptionsFor(const NodeOptions& node) {
  ParticipantOptions p;
  p.profiles_dir = node.DdsProfilesDir();
  p.profile = node.dds_profile;
  p.domain = node.domain;
  p.name = node.name;
  p.security_dir = node.security_dir;
  p.identity = node.name;
  return p;
}

void LoadProfiles(const std::string& dir) {
  std::lock_guard<std::mutex> lock(ProfileManagerMutex());
  LoadProfilesLocked(dir);
}

namespace {
void LoadProfilesLocked(const std::string& dir) {
  // The profile manager is process-wide; loading a file twice would redefine its profiles.
  static std::set<std::string> loaded;

  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw DdsError("DDS profiles folder '" + dir + "' does not exist (set --dds-profiles or BEATSYNC_CONFIG_DIR)");
  // Also reads FASTRTPS_DEFAULT_PROFILES_FILE if the user set one; must precede any default QoS read.
  DomainParticipantFactory::get_instance()->load_profiles();
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().extension() == ".xml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw DdsError("no *.xml DDS profiles in '" + dir + "'");
  for (const auto& f : files) {
    const std::string canonical = fs::weakly_canonical(f).string();
    if (loaded.count(canonical)) continue;
    if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(canonical) != ReturnCode_t::RETCODE_OK)
      throw DdsError("DDS profile file '" + canonical + "' does not parse (Fast DDS's log above says where)");
    loaded.insert(canonical);
  }
}
}  // namespace

std::optional<double> ReaderProfileDeadlineS(const std::string& dir, const std::string& profile) {
  std::lock_guard<std::mutex> lock(ProfileManagerMutex());
  LoadProfilesLocked(dir);
  eprosima::fastrtps::SubscriberAttributes atts;
  if (eprosima::fastrtps::xmlparser::XMLProfileManager::fillSubscriberAttributes(profile, atts, false) !=
      eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK)
    return std::nullopt;
  const auto& d = atts.qos.m_deadline.period;
  if (d == eprosima::fastrtps::c_TimeInfinite) return std::nullopt;
  return static_cast<double>(d.seconds) + 1e-9 * static_cast<double>(d.nanosec);
}

// Refused authentications and the names of discovered participants, from Fast DDS's thread.
class Participant::Events : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit Events(std::string self) : self_(std::move(self)) {}
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (spdlog::should_log(spdlog::level::debug)) {
      std::ostringstream guid;
      guid << info.guid;
      spdlog::debug("participant {}: {} participant {}", self_,
                    info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT
                        ? "authorised"
                        : "refused",
                    guid.str());
    }
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
      std::lock_guard<std::mutex> lock(mutex_);
      authenticated_.insert(Prefix(info.guid));
      return;
    }
    std::ostringstream guid;
    guid << info.guid;
    SecurityEvent e;
    e.system_ns = RealClock().SystemNowNs();
    e.what = "authentication of participant " + guid.str() + " refused";
    std::function<void(const SecurityEvent&)> cb;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++count_;
      // A refused participant retries its handshake every second: it is one event.
      if (!refused_.insert(guid.str()).second) return;
      cb = callback_;
    }
    spdlog::warn("DDS-Security ({}): {}", self_, e.what);
    if (cb) cb(e);
  }
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    // Which participants this one discovered and when, for a pair that never matched (debug level).
    if (spdlog::should_log(spdlog::level::debug)) {
      std::ostringstream guid;
      guid << info.info.m_guid;
      static constexpr const char* kStatus[] = {"discovered", "changed", "removed", "dropped", "ignored"};
      const auto index = static_cast<std::size_t>(info.status);
      spdlog::debug("participant {}: {} participant {} '{}'", self_, index < 5 ? kStatus[index] : "?", guid.str(),
                    info.info.m_participantName.to_string());
    }
    const std::array<std::uint8_t, 12> prefix = Prefix(info.info.m_guid);
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == Status::DISCOVERED_PARTICIPANT || info.status == Status::CHANGED_QOS_PARTICIPANT) {
      names_[prefix] = info.info.m_participantName.to_string();
    } else {
      names_.erase(prefix);
      authenticated_.erase(prefix);
    }
  }
  int authenticated() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<int>(authenticated_.size());
  }
  void SetCallback(std::function<void(const SecurityEvent&)> cb) {
    std::lock_guard<std::mutex> lock(mutex_);
    callback_ = std::move(cb);
  }
  int count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  std::string Name(const std::array<std::uint8_t, 12>& prefix) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = names_.find(prefix);
    return it == names_.end() ? std::string() : it->second;
  }

 private:
  const std::string self_;
  mutable std::mutex mutex_;
  std::function<void(const SecurityEvent&)> callback_;
  int count_ = 0;
  std::set<std::string> refused_;
  std::map<std::array<std::uint8_t, 12>, std::string> names_;
  std::set<std::array<std::uint8_t, 12>> authenticated_;

  static std::array<std::uint8_t, 12> Prefix(const eprosima::fastrtps::rtps::GUID_t& guid) {
    std::array<std::uint8_t, 12> prefix{};
    std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), prefix.begin());
    return prefix;
  }
};

namespace {
// Adds the DDS-Security properties of `identity` in keystore `dir` (its security.xml, made by
// deploy/security/make-keystore.sh) to `qos`.
void AddSecurity(const std::string& dir, const std::string& identity,
                 eprosima::fastdds::dds::DomainParticipantQos& qos) {
  namespace fs = std::filesystem;
  const fs::path file = fs::path(dir) / "nodes" / identity / "security.xml";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw DdsError("keystore '" + dir + "' does not exist (make one with deploy/security/make-keystore.sh init " + dir + ")");
  if (!fs::is_regular_file(file, ec))
    throw DdsError("keystore '" + dir + "' has no identity '" + identity + "' (no " + file.string() +
                   "; make one with deploy/security/make-keystore.sh node " + dir + " " + identity + ")");
  // (called with ProfileManagerMutex() held)
  static std::set<std::string> loaded;
  auto* factory = DomainParticipantFactory::get_instance();
  const std::string canonical = fs::weakly_canonical(file).string();
  if (!loaded.count(canonical)) {
    if (factory->load_XML_profiles_file(canonical) != ReturnCode_t::RETCODE_OK)
      throw DdsError("security profile '" + canonical + "' does not parse (Fast DDS's log above says where)");
    loaded.insert(canonical);
  }
  eprosima::fastdds::dds::DomainParticipantQos secure;
  const std::string profile = "security:" + identity;
  if (factory->get_participant_qos_from_profile(profile, secure) != ReturnCode_t::RETCODE_OK)
    throw DdsError("'" + file.string() + "' has no participant profile '" + profile + "'");
  int added = 0;
  for (const auto& property : secure.properties().properties()) {
    if (property.name().rfind("dds.sec.", 0) != 0) continue;
    qos.properties().properties().emplace_back(property.name(), property.value());
    ++added;
  }
  if (added == 0) throw DdsError("'" + file.string() + "': profile '" + profile + "' sets no dds.sec.* property");
}
}  // namespace

Participant::Participant(ParticipantOptions options) : options_(std::move(options)) {}

void Participant::OnSecurityEvent(std::function<void(const SecurityEvent&)> callback) {
  events_->SetCallback(std::move(callback));
}

int Participant::security_events() const { return events_->count(); }

int Participant::authenticated_participants() const { return events_ ? events_->authenticated() : 0; }

std::string Participant::ParticipantName(const std::array<std::uint8_t, 12>& guid_prefix) const {
  return events_->Name(guid_prefix);
}

namespace {
// BEATSYNC_FASTDDS_LOG=error|warning|info: how much of Fast DDS's own log reaches stderr
// (its default: errors only). For finding what the library did not say at error level.
void SetFastDdsVerbosity() {
  static std::once_flag once;
  std::call_once(once, [] {
    const char* v = std::getenv("BEATSYNC_FASTDDS_LOG");
    if (v == nullptr || *v == '\0') return;
    using eprosima::fastdds::dds::Log;
    const std::string level = v;
    if (level == "error") Log::SetVerbosity(Log::Error);
    else if (level == "warning") Log::SetVerbosity(Log::Warning);
    else if (level == "info") Log::SetVerbosity(Log::Info);
    else throw DdsError("BEATSYNC_FASTDDS_LOG: '" + level + "' is not error, warning or info");
  });
}
}  // namespace

std::unique_ptr<Participant> Participant::Create(const ParticipantOptions& options) {
  SetFastDdsVerbosity();
  if (options.domain < 0 || options.domain > kMaxDdsDomain)
    throw DdsError("DDS domain " + std::to_string(options.domain) + " is outside 0.." + std::to_string(kMaxDdsDomain));
  std::unique_ptr<Participant> p(new Participant(options));
  auto* factory = DomainParticipantFactory::get_instance();
  eprosima::fastdds::dds::DomainParticipantQos qos;
  {  // the profile manager, under its lock (profiles_lock.hpp)
    std::unique_lock<std::mutex> profiles(ProfileManagerMutex());
    LoadProfilesLocked(options.profiles_dir);
    // No intraprocess delivery between the participants of one process (the recorder's bulk one,
    // the tests'): they talk over the transports, as the nodes of a system do. With it, Fast DDS
    // 2.9 deadlocked two participants' event threads: each one's liveliness writer delivering into
    // the other's liveliness reader under the reader's lock (seen hung in a fresh-clone run of
    // clock_sync_test). It also meant in-process security tests bypassed encryption.
    // Set once, before any participant of the process reads it.
    static bool library_set = false;
    if (!library_set) {
      eprosima::fastrtps::LibrarySettingsAttributes library;
      library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
      eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
      library_set = true;
    }
    if (factory->get_participant_qos_from_profile(options.profile, qos) != ReturnCode_t::RETCODE_OK)
      throw DdsError("no participant profile '" + options.profile + "' in " + options.profiles_dir);
    if (!options.security_dir.empty())
      AddSecurity(options.security_dir, options.identity.empty() ? options.name : options.identity, qos);
  }
  if (!options.name.empty()) qos.name(options.name);
  if (!options.security_dir.empty()) {
    // Without the guard, Fast DDS 2.9.1 can leave a pair of participants unauthenticated for good.
    const SecurityMatchingGuardStatus guard = SecurityMatchingGuard();
    if (!guard.installed)
      spdlog::warn("DDS-Security ({}): the guard against Fast DDS 2.9.1's matching race is not in place: {}",
                   options.name, guard.problem);
    // Without the memo every decoded message derives its session key again: correct, and slower.
    if (const std::string bad = SessionKeyMemoSettingError(); !bad.empty()) throw DdsError(bad);
    const SecuritySessionKeysStatus keys = SecuritySessionKeys();
    if (!keys.enabled)
      spdlog::info("DDS-Security ({}): session-key memo off (BEATSYNC_SESSION_KEY_MEMO=off)", options.name);
    else if (!keys.installed)
      spdlog::warn("DDS-Security ({}): session keys are derived for every message (the memo is not in place: {})",
                   options.name, keys.problem);
  }
  // A restarted node (beatsync-launch): participant ids from BEATSYNC_PARTICIPANT_ID_BASE on,
  // not the first free one, which is the dead process's. Its shared-memory port (numbered from
  // the id) is still mapped by the writers that served the dead one, and a writer whose port
  // to a SIGKILLed reader filled up delivered nothing to the new reader on that port (a
  // restarted safety monitor got no ecg/wave, 2 restarts in 5, until the ECG detector itself
  // restarted).
  if (const char* base = std::getenv("BEATSYNC_PARTICIPANT_ID_BASE"); base != nullptr && *base != '\0') {
    char* end = nullptr;
    const long id = std::strtol(base, &end, 10);
    if (end == base || *end != '\0' || id < 0 || id > 115)
      throw DdsError(std::string("BEATSYNC_PARTICIPANT_ID_BASE: '") + base + "' is not a participant id in 0..115");
    static std::atomic<int> created{0};  // a node's second participant (a bulk one) takes the next id
    qos.wire_protocol().participant_id = static_cast<std::int32_t>(id) + created.fetch_add(1);
  }
  p->events_ = std::make_unique<Events>(options.name);
  // No status of its entities goes to this listener (they have their own): only discovery and
  // authentication, which no mask filters. Only where something needs it: in one fresh-clone
  // run with a listener on every participant, controller-primary hung at its stop (not proven
  // to be the listener's doing).
  const bool listen = options.track_participant_names || !options.security_dir.empty();
  p->participant_ = factory->create_participant(options.domain, qos, listen ? p->events_.get() : nullptr,
                                                eprosima::fastdds::dds::StatusMask::none());
  if (p->participant_ == nullptr)
    throw DdsError("Fast DDS could not create a participant with profile '" + options.profile + "' on domain " +
                   std::to_string(options.domain) +
                   (options.security_dir.empty()
                        ? std::string()
                        : " with identity '" + (options.identity.empty() ? options.name : options.identity) +
                              "' of keystore '" + options.security_dir +
                              "' (its certificate, key or permissions were refused: Fast DDS's log above says which)"));
  p->publisher_ = p->participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  p->subscriber_ = p->participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (p->publisher_ == nullptr || p->subscriber_ == nullptr) throw DdsError("could not create publisher/subscriber");
  return p;
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

eprosima::fastdds::dds::Topic* Participant::GetTopicImpl(const std::string& name,
                                                         eprosima::fastdds::dds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = topics_.find(name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name())
      throw DdsError("topic '" + name + "' already has type " + it->second->get_type_name() + ", not " +
                     type.get_type_name());
    return it->second;
  }
  type.register_type(participant_);
  auto* topic = participant_->create_topic(name, type.get_type_name(), eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("could not create topic '" + name + "' of type " + type.get_type_name());
  topics_[name] = topic;
  return topic;
}

}  // namespace beatsync::dds
