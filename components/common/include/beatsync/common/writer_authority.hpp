// Who may write a topic, beside DDS-Security's permissions (defence in depth, and the only
// check on a system without security): the writers the system configuration names. A sample is
// accepted when its writer's participant has one of those names and the sample says it comes
// from that participant (its header's source_id), so that neither a stranger's participant nor
// a stranger's sample claiming a controller's source_id moves the tool.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace beatsync {

class WriterAuthority {
 public:
  // `allowed`: participant names (the nodes' --name), e.g. controller-primary, controller-backup.
  explicit WriterAuthority(std::vector<std::string> allowed);

  // nullopt when the writer may write; else why not. `participant_name` is the name its
  // participant announced in discovery (empty: not a participant this one has discovered).
  std::optional<std::string> Refusal(const std::string& participant_name, const std::string& source_id) const;

  const std::vector<std::string>& allowed() const { return allowed_; }
  // "controller-primary, controller-backup"
  std::string AllowedList() const;

 private:
  std::vector<std::string> allowed_;
};

}  // namespace beatsync
