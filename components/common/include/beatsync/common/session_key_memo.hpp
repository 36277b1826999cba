// A memo of DDS-Security session keys, so that a key is derived once per session rather than
// once per message.
//
// The builtin cryptographic plugin of the DDS Security specification (AES-GCM-GMAC) derives each
// session key as HMAC-SHA256(master key, "SessionKey" | master salt | session id), and
// "SessionReceiverKey" for a receiver-specific key: a pure function of those inputs. A sender
// moves to a new session every few dozen messages; Fast DDS 2.9.1 derives the key again for
// every message it decodes (6 us of CPU on one thread of this project's test host, 12 us with
// two at once: benchmarks/security_benchmark.cpp). The memo holds the last derivations, each
// with every byte of its inputs, so a lookup returns a key only for exactly the inputs it was
// derived from.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace beatsync {

class SessionKeyMemo {
 public:
  using Key = std::array<std::uint8_t, 32>;

  // What a derivation reads: the first `key_length` bytes of the master key and of the master
  // salt (16 for AES-128, 32 for AES-256), the session id, and which of the two labels.
  struct Inputs {
    bool receiver_specific = false;
    int key_length = 0;
    std::uint32_t session_id = 0;
    const std::uint8_t* master_key = nullptr;   // key_length bytes
    const std::uint8_t* master_salt = nullptr;  // key_length bytes
  };

  static constexpr std::size_t kSlots = 64;  // one session per remote sender and kind, at most

  SessionKeyMemo() = default;
  SessionKeyMemo(const SessionKeyMemo&) = delete;
  SessionKeyMemo& operator=(const SessionKeyMemo&) = delete;
  ~SessionKeyMemo();  // wipes every key it holds

  // Whether inputs of this length can be held (1 to 32 bytes); others are never looked up.
  static bool Holds(int key_length) { return key_length > 0 && key_length <= 32; }

  // The key derived from exactly `in`, or nullptr.
  const Key* Find(const Inputs& in) const;
  // Holds `key` as derived from `in`, in place of whatever held the same slot.
  void Store(const Inputs& in, const Key& key);

 private:
  struct Slot {
    bool used = false;
    bool receiver_specific = false;
    int key_length = 0;
    std::uint32_t session_id = 0;
    Key master_key{};
    Key master_salt{};
    Key key{};
  };
  static std::size_t SlotOf(const Inputs& in);
  static bool Same(const Slot& s, const Inputs& in);

  std::array<Slot, kSlots> slots_{};
};

}  // namespace beatsync
