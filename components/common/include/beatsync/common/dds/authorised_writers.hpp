// WriterAuthority on a reader's samples: the name of each sample's writer participant, from
// the participant's discovery, checked against the writers the system names.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "beatsync/common/dds/participant.hpp"
#include "beatsync/common/dds/reader.hpp"
#include "beatsync/common/writer_authority.hpp"

namespace beatsync::dds {

class AuthorisedWriters {
 public:
  AuthorisedWriters(const Participant& participant, WriterAuthority authority)
      : participant_(participant), authority_(std::move(authority)) {}

  // nullopt: the sample may be accepted; else why not. Not thread-safe: one reader's callback.
  std::optional<std::string> Refusal(const ReceiveInfo& info, const std::string& source_id) {
    auto it = names_.find(info.writer_participant);
    if (it == names_.end()) {
      std::string name = participant_.ParticipantName(info.writer_participant);
      if (name.empty()) return authority_.Refusal(name, source_id);  // not cached: discovery may still come
      it = names_.emplace(info.writer_participant, std::move(name)).first;
    }
    return authority_.Refusal(it->second, source_id);
  }
  const WriterAuthority& authority() const { return authority_; }

 private:
  const Participant& participant_;
  WriterAuthority authority_;
  std::map<std::array<std::uint8_t, 12>, std::string> names_;  // a GUID prefix names one participant for good
};

}  // namespace beatsync::dds
