// The session-key memo returns a key only for exactly the inputs it was derived from: every
// byte of the master key and salt it reads, the session id, the label and the length.
#include "beatsync/common/session_key_memo.hpp"

#include <gtest/gtest.h>

namespace beatsync {
namespace {

using Key = SessionKeyMemo::Key;

Key Filled(std::uint8_t first) {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(first + 7 * i);
  return k;
}

struct Derivation {
  Key master_key = Filled(1);
  Key master_salt = Filled(100);
  bool receiver_specific = false;
  int key_length = 32;
  std::uint32_t session_id = 5;
  SessionKeyMemo::Inputs inputs() const {
    return {receiver_specific, key_length, session_id, master_key.data(), master_salt.data()};
  }
};

TEST(SessionKeyMemo, ReturnsTheHeldKeyForTheSameInputsOnly) {
  SessionKeyMemo memo;
  Derivation d;
  EXPECT_EQ(memo.Find(d.inputs()), nullptr) << "nothing held yet";
  const Key derived = Filled(200);
  memo.Store(d.inputs(), derived);
  const Key* held = memo.Find(d.inputs());
  ASSERT_NE(held, nullptr);
  EXPECT_EQ(*held, derived);
  // The same values in other buffers: still the same inputs.
  Derivation copy = d;
  ASSERT_NE(memo.Find(copy.inputs()), nullptr);
  EXPECT_EQ(*memo.Find(copy.inputs()), derived);
}

TEST(SessionKeyMemo, AnyInputThatDiffersIsNotFound) {
  SessionKeyMemo memo;
  const Derivation d;
  memo.Store(d.inputs(), Filled(200));
  for (std::size_t byte : {std::size_t{0}, std::size_t{15}, std::size_t{31}}) {
    Derivation other = d;
    other.master_key[byte] ^= 1;
    EXPECT_EQ(memo.Find(other.inputs()), nullptr) << "master key byte " << byte;
    other = d;
    other.master_salt[byte] ^= 0x80;
    EXPECT_EQ(memo.Find(other.inputs()), nullptr) << "master salt byte " << byte;
  }
  Derivation other = d;
  other.session_id = 6;
  EXPECT_EQ(memo.Find(other.inputs()), nullptr) << "the next session";
  other = d;
  other.receiver_specific = true;
  EXPECT_EQ(memo.Find(other.inputs()), nullptr) << "the receiver-specific label";
  other = d;
  other.key_length = 16;
  EXPECT_EQ(memo.Find(other.inputs()), nullptr) << "AES-128's 16 bytes of the same material";
}

TEST(SessionKeyMemo, OnlyTheBytesOfTheKeyLengthCount) {
  // An AES-128 derivation reads 16 bytes of each; what lies beyond does not make it another.
  SessionKeyMemo memo;
  Derivation d;
  d.key_length = 16;
  memo.Store(d.inputs(), Filled(50));
  Derivation beyond = d;
  beyond.master_key[16] ^= 0xff;
  beyond.master_salt[31] ^= 0xff;
  ASSERT_NE(memo.Find(beyond.inputs()), nullptr);
  EXPECT_EQ(*memo.Find(beyond.inputs()), Filled(50));
}

TEST(SessionKeyMemo, LengthsOutsideOneTo32AreNeverHeld) {
  SessionKeyMemo memo;
  for (int length : {0, -1, 33}) {
    Derivation d;
    d.key_length = length;
    EXPECT_FALSE(SessionKeyMemo::Holds(length));
    memo.Store(d.inputs(), Filled(9));
    EXPECT_EQ(memo.Find(d.inputs()), nullptr) << length;
  }
}

TEST(SessionKeyMemo, ManySessionsKeepTheNewestOfEachSlotAndNeverAWrongKey) {
  // 1000 sessions of one sender through 64 slots: each lookup right after its store finds it,
  // and an old session is either found with its own key or not found at all.
  SessionKeyMemo memo;
  Derivation d;
  auto key_of = [](std::uint32_t session) { return Filled(static_cast<std::uint8_t>(session * 3 + 1)); };
  for (std::uint32_t s = 0; s < 1000; ++s) {
    d.session_id = s;
    memo.Store(d.inputs(), key_of(s));
    ASSERT_NE(memo.Find(d.inputs()), nullptr) << s;
  }
  int found = 0;
  for (std::uint32_t s = 0; s < 1000; ++s) {
    d.session_id = s;
    if (const Key* k = memo.Find(d.inputs())) {
      ++found;
      EXPECT_EQ(*k, key_of(s)) << s;
    }
  }
  EXPECT_GT(found, 0);
  EXPECT_LE(found, static_cast<int>(SessionKeyMemo::kSlots));
}

}  // namespace
}  // namespace beatsync
