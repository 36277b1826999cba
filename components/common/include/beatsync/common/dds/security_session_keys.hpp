#pragma once
// Session keys derived once per session, not once per message, in Fast DDS 2.9.1's DDS-Security
// (Debian 12's library).
//
// Its cryptographic plugin derives the session key of every RTPS message it decodes
// (AESGCMGMAC_Transform::compute_sessionkey, an HMAC-SHA256 set up through OpenSSL 3's
// EVP_PKEY_new_mac_key and EVP_DigestSign*), although a sender keeps one session for several
// dozen messages. In the secure system it was the largest single cost of security: the nodes'
// CPU, and through it the loop's latency (docs/results.md, "Security").
//
// As with the matching guard (security_matching_guard.hpp), the library calls that function
// through its procedure linkage table, so a definition of the same symbol exported from the
// program takes its place (components/common/CMakeLists.txt). Ours looks the inputs up in a
// per-thread SessionKeyMemo (session_key_memo.hpp), which returns a key only for exactly the
// bytes it was derived from, and otherwise runs the library's own derivation and holds its
// result. The keys are those the library would derive; only how often it derives them changes.
//
// BEATSYNC_SESSION_KEY_MEMO=off in a node's environment turns the memo off (every derivation is
// the library's), to measure what it saves (scripts/security_cost.sh); unset or "on", it is on.
#include <cstdint>
#include <string>

namespace beatsync::dds {

// The library's AESGCMGMAC_Transform::compute_sessionkey(std::array<uint8_t, 32>& session_key,
// bool receiver_specific, const std::array<uint8_t, 32>& master_key,
// const std::array<uint8_t, 32>& master_salt, uint32_t session_id, int key_len), which the memo
// takes the place of (components/common/CMakeLists.txt exports the same name).
#define BEATSYNC_COMPUTE_SESSIONKEY_SYMBOL \
  "_ZN8eprosima8fastrtps4rtps8security20AESGCMGMAC_Transform18compute_sessionkeyERSt5arrayIhLm32EEbRKS5_S8_ji"

struct SecuritySessionKeysStatus {
  bool installed = false;        // the library's derivations reach our definition
  bool enabled = true;           // false with BEATSYNC_SESSION_KEY_MEMO=off
  std::uint64_t derived = 0;     // derivations run by the library so far
  std::uint64_t reused = 0;      // keys returned from the memo instead
  std::string problem;           // why it is not installed (empty when it is)
};

// Whether the memo is in place in this process, and how often it served.
SecuritySessionKeysStatus SecuritySessionKeys();

// Empty if BEATSYNC_SESSION_KEY_MEMO is unset, "on" or "off"; else what is wrong with it.
std::string SessionKeyMemoSettingError();

}  // namespace beatsync::dds
