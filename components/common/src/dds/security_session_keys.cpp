#include "beatsync/common/dds/security_session_keys.hpp"

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "beatsync/common/session_key_memo.hpp"
#include "interposition.hpp"

// BEATSYNC_COMPUTE_SESSIONKEY_SYMBOL (the header) is a non-virtual member function: `this` first,
// references as pointers (x86-64 and AArch64). Every other derivation of the plugin calls it.
using SessionKeyBytes = std::array<std::uint8_t, 32>;

extern "C" void beatsync_memoised_compute_sessionkey(void* self, SessionKeyBytes* session_key, bool receiver_specific,
                                                     const SessionKeyBytes* master_key,
                                                     const SessionKeyBytes* master_salt, std::uint32_t session_id,
                                                     int key_len) __asm__(BEATSYNC_COMPUTE_SESSIONKEY_SYMBOL);

namespace {

using ComputeSessionKey = void (*)(void*, SessionKeyBytes*, bool, const SessionKeyBytes*, const SessionKeyBytes*,
                                   std::uint32_t, int);

// Per thread: the library decodes on its receive threads, and each thread's own memo needs no
// lock. A sender's messages reach one receiver on one or two of them.
thread_local beatsync::SessionKeyMemo t_memo;
std::atomic<std::uint64_t> g_derived{0};
constexpr const char* kSettingVariable = "BEATSYNC_SESSION_KEY_MEMO";

// Read once; SessionKeyMemoSettingError() refuses any value but on and off before a secure
// participant exists (Participant::Create).
bool MemoEnabled() {
  const char* v = std::getenv(kSettingVariable);
  return v == nullptr || std::strcmp(v, "off") != 0;
}
std::atomic<std::uint64_t> g_reused{0};

}  // namespace

extern "C" void beatsync_memoised_compute_sessionkey(void* self, SessionKeyBytes* session_key, bool receiver_specific,
                                                     const SessionKeyBytes* master_key,
                                                     const SessionKeyBytes* master_salt, std::uint32_t session_id,
                                                     int key_len) {
  static const auto library = reinterpret_cast<ComputeSessionKey>(
      beatsync::dds::interposition::LibraryDefinitionOrAbort(BEATSYNC_COMPUTE_SESSIONKEY_SYMBOL));
  static const bool enabled = MemoEnabled();
  if (!enabled) {
    library(self, session_key, receiver_specific, master_key, master_salt, session_id, key_len);
    g_derived.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const beatsync::SessionKeyMemo::Inputs in{receiver_specific, key_len, session_id, master_key->data(),
                                            master_salt->data()};
  if (const SessionKeyBytes* held = t_memo.Find(in)) {
    *session_key = *held;
    g_reused.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  library(self, session_key, receiver_specific, master_key, master_salt, session_id, key_len);
  t_memo.Store(in, *session_key);
  g_derived.fetch_add(1, std::memory_order_relaxed);
}

namespace beatsync::dds {

SecuritySessionKeysStatus SecuritySessionKeys() {
  SecuritySessionKeysStatus s;
  s.derived = g_derived.load();
  s.reused = g_reused.load();
  s.problem = interposition::Problem(BEATSYNC_COMPUTE_SESSIONKEY_SYMBOL,
                                     reinterpret_cast<const void*>(&beatsync_memoised_compute_sessionkey));
  s.installed = s.problem.empty();
  s.enabled = MemoEnabled();
  return s;
}

std::string SessionKeyMemoSettingError() {
  const char* v = std::getenv(kSettingVariable);
  if (v == nullptr || std::strcmp(v, "on") == 0 || std::strcmp(v, "off") == 0) return "";
  return std::string(kSettingVariable) + ": '" + v + "' is neither on nor off";
}

}  // namespace beatsync::dds
