// What DDS-Security costs per message in Fast DDS 2.9.1's builtin cryptographic plugin, and what
// the session-key memo saves (docs/results.md, "Security"): the plugin's own session-key
// derivation (AESGCMGMAC_Transform::compute_sessionkey, called through the library), the memo in
// front of it, and the OpenSSL calls the plugin makes for each message it encodes: a cipher
// context initialised from the legacy AES-256-GCM object, the encryption with its tag, and the
// random IV suffix.
//   build/bin/security_benchmark
#include <benchmark/benchmark.h>
#include <dlfcn.h>
#include <openssl/evp.h>
#include <openssl/rand.h>

#include <array>
#include <cstdint>
#include <stdexcept>

#include "beatsync/common/dds/security_session_keys.hpp"

namespace {

constexpr const char* kSymbol = BEATSYNC_COMPUTE_SESSIONKEY_SYMBOL;
using Key = std::array<std::uint8_t, 32>;
using Derive = void (*)(void*, Key*, bool, const Key*, const Key*, std::uint32_t, int);

struct Material {
  Key master_key{}, master_salt{};
  Material() {
    for (std::size_t i = 0; i < 32; ++i) {
      master_key[i] = static_cast<std::uint8_t>(0x30 + i);
      master_salt[i] = static_cast<std::uint8_t>(0xa0 ^ i);
    }
  }
};

// Fast DDS itself: this program calls none of its functions, so it is loaded here.
void* FastDds() {
  static void* handle = dlopen("libfastrtps.so.2.9", RTLD_NOW | RTLD_GLOBAL);
  if (handle == nullptr) throw std::runtime_error(std::string("cannot load libfastrtps.so.2.9: ") + dlerror());
  return handle;
}

// The library's own definition (handle: FastDds()), or the one its calls reach (RTLD_DEFAULT).
Derive Resolve(void* handle) {
  auto f = reinterpret_cast<Derive>(dlsym(handle, kSymbol));
  if (f == nullptr) throw std::runtime_error(std::string("no ") + kSymbol + " in this Fast DDS");
  return f;
}

// The library's derivation, as it runs for every decoded message without the memo.
void BM_SessionKeyLibrary(benchmark::State& state) {
  const Derive library = Resolve(FastDds());
  const Material m;
  alignas(64) unsigned char transform[256] = {};
  Key out{};
  for (auto _ : state) {
    library(transform, &out, false, &m.master_key, &m.master_salt, 7, 32);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_SessionKeyLibrary)->Threads(1)->Threads(2);

// The memo, the sender moving to a new session every `state.range(0)` messages (32: the
// plugin's default), as the library's calls reach it.
void BM_SessionKeyMemo(benchmark::State& state) {
  FastDds();
  const beatsync::dds::SecuritySessionKeysStatus s = beatsync::dds::SecuritySessionKeys();
  if (!s.installed || !s.enabled) {
    state.SkipWithError(s.installed ? "BEATSYNC_SESSION_KEY_MEMO=off" : s.problem.c_str());
    return;
  }
  const Derive bound = Resolve(RTLD_DEFAULT);
  const Material m;
  alignas(64) unsigned char transform[256] = {};
  Key out{};
  const std::int64_t per_session = state.range(0);
  std::int64_t n = 0;
  for (auto _ : state) {
    bound(transform, &out, false, &m.master_key, &m.master_salt, static_cast<std::uint32_t>(n++ / per_session), 32);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_SessionKeyMemo)->Arg(32)->Arg(1 << 30)->Threads(1)->Threads(2);

// One message's encryption as the plugin does it: EVP_EncryptInit with EVP_aes_256_gcm() (OpenSSL
// 3 looks the algorithm up each time), the payload, the tag.
void BM_EncryptMessage(benchmark::State& state) {
  const Material m;
  std::array<unsigned char, 12> iv{};
  std::vector<unsigned char> plain(static_cast<std::size_t>(state.range(0)), 0x5a), cipher(plain.size() + 32);
  std::array<unsigned char, 16> tag{};
  for (auto _ : state) {
    EVP_CIPHER_CTX* ctx = EVP_CIPHER_CTX_new();
    int n = 0, final_n = 0;
    EVP_EncryptInit(ctx, EVP_aes_256_gcm(), m.master_key.data(), iv.data());
    EVP_EncryptUpdate(ctx, cipher.data(), &n, plain.data(), static_cast<int>(plain.size()));
    EVP_EncryptFinal(ctx, cipher.data() + n, &final_n);
    EVP_CIPHER_CTX_ctrl(ctx, EVP_CTRL_GCM_GET_TAG, 16, tag.data());
    EVP_CIPHER_CTX_free(ctx);
    benchmark::DoNotOptimize(tag);
  }
  state.SetBytesProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_EncryptMessage)->Arg(200)->Arg(65536)->Threads(1)->Threads(2);

// The 8 random bytes of each message's IV.
void BM_RandomIvSuffix(benchmark::State& state) {
  std::array<unsigned char, 8> suffix{};
  for (auto _ : state) {
    RAND_bytes(suffix.data(), static_cast<int>(suffix.size()));
    benchmark::DoNotOptimize(suffix);
  }
}
BENCHMARK(BM_RandomIvSuffix)->Threads(1)->Threads(2);

}  // namespace

BENCHMARK_MAIN();
