#include "beatsync/common/session_key_memo.hpp"

#include <string.h>  // explicit_bzero

#include <cstring>

namespace beatsync {

SessionKeyMemo::~SessionKeyMemo() { explicit_bzero(slots_.data(), sizeof slots_); }

std::size_t SessionKeyMemo::SlotOf(const Inputs& in) {
  // FNV-1a over what tells sessions apart: the session id, the label and the master key (one
  // per sender). The slot is only a place to look; Same() compares every input byte.
  std::uint32_t h = 2166136261u;
  auto mix = [&h](std::uint8_t b) { h = (h ^ b) * 16777619u; };
  for (int i = 0; i < 4; ++i) mix(static_cast<std::uint8_t>(in.session_id >> (8 * i)));
  mix(in.receiver_specific ? 1 : 0);
  for (int i = 0; i < in.key_length; ++i) mix(in.master_key[i]);
  return h % kSlots;
}

bool SessionKeyMemo::Same(const Slot& s, const Inputs& in) {
  const auto n = static_cast<std::size_t>(in.key_length);
  return s.used && s.receiver_specific == in.receiver_specific && s.key_length == in.key_length &&
         s.session_id == in.session_id && std::memcmp(s.master_key.data(), in.master_key, n) == 0 &&
         std::memcmp(s.master_salt.data(), in.master_salt, n) == 0;
}

const SessionKeyMemo::Key* SessionKeyMemo::Find(const Inputs& in) const {
  if (!Holds(in.key_length)) return nullptr;
  const Slot& s = slots_[SlotOf(in)];
  return Same(s, in) ? &s.key : nullptr;
}

void SessionKeyMemo::Store(const Inputs& in, const Key& key) {
  if (!Holds(in.key_length)) return;
  Slot& s = slots_[SlotOf(in)];
  explicit_bzero(&s, sizeof s);
  const auto n = static_cast<std::size_t>(in.key_length);
  s.used = true;
  s.receiver_specific = in.receiver_specific;
  s.key_length = in.key_length;
  s.session_id = in.session_id;
  std::memcpy(s.master_key.data(), in.master_key, n);
  std::memcpy(s.master_salt.data(), in.master_salt, n);
  s.key = key;
}

}  // namespace beatsync
