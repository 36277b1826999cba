#include "beatsync/common/writer_authority.hpp"

#include <algorithm>

namespace beatsync {

WriterAuthority::WriterAuthority(std::vector<std::string> allowed) : allowed_(std::move(allowed)) {}

std::string WriterAuthority::AllowedList() const {
  std::string out;
  for (const auto& a : allowed_) out += (out.empty() ? "" : ", ") + a;
  return out;
}

std::optional<std::string> WriterAuthority::Refusal(const std::string& participant_name,
                                                    const std::string& source_id) const {
  if (participant_name.empty())
    return "a writer of an undiscovered participant (source_id '" + source_id + "')";
  if (std::find(allowed_.begin(), allowed_.end(), participant_name) == allowed_.end())
    return "participant '" + participant_name + "' is not one of the writers the system names (" + AllowedList() + ")";
  if (source_id != participant_name)
    return "participant '" + participant_name + "' wrote a sample claiming source_id '" + source_id + "'";
  return std::nullopt;
}

}  // namespace beatsync
