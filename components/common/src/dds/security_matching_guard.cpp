#include "beatsync/common/dds/security_matching_guard.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>

// The two SecurityManager member functions of Fast DDS 2.9 whose calls are serialised here
// (security_matching_guard.hpp says why). A non-virtual member function takes `this` as its first
// argument on x86-64 and AArch64, so a free function of (void*, const void*) has its ABI.
#define BEATSYNC_MATCH_BUILTIN_SYMBOL \
  "_ZN8eprosima8fastrtps4rtps8security15SecurityManager23match_builtin_endpointsERKNS1_20ParticipantProxyDataE"
#define BEATSYNC_MATCH_KEY_EXCHANGE_SYMBOL                                                       \
  "_ZN8eprosima8fastrtps4rtps8security15SecurityManager36match_builtin_key_exchange_endpointsERK" \
  "NS1_20ParticipantProxyDataE"

extern "C" {
void beatsync_serialised_match_builtin_endpoints(void* self, const void* participant_data) __asm__(
    BEATSYNC_MATCH_BUILTIN_SYMBOL);
void beatsync_serialised_match_builtin_key_exchange_endpoints(void* self, const void* participant_data) __asm__(
    BEATSYNC_MATCH_KEY_EXCHANGE_SYMBOL);
}

namespace {

using MatchFunction = void (*)(void*, const void*);

// The library's own definition: the next one after ours in the lookup order.
MatchFunction LibraryDefinition(const char* symbol) {
  return reinterpret_cast<MatchFunction>(dlsym(RTLD_NEXT, symbol));
}

// One lock per function: each guards its own pair of proxies, and the two run on different
// threads holding different endpoint locks (discovery's, and the authentication reader's), so
// one lock for both could deadlock.
std::mutex g_builtin_mutex;
std::mutex g_key_exchange_mutex;
std::atomic<std::uint64_t> g_builtin_calls{0};
std::atomic<std::uint64_t> g_key_exchange_calls{0};

[[noreturn]] void Missing(const char* symbol) {
  // Only the library calls these; if it did, it has the symbol. Reaching here means the process
  // mixes libraries: say so rather than skip the match silently.
  const char* why = dlerror();
  std::fprintf(stderr, "beatsync: Fast DDS's %s is not found (dlsym: %s); stopping\n", symbol,
               why != nullptr ? why : "no such symbol");
  std::abort();
}

}  // namespace

extern "C" void beatsync_serialised_match_builtin_endpoints(void* self, const void* participant_data) {
  static const MatchFunction library = LibraryDefinition(BEATSYNC_MATCH_BUILTIN_SYMBOL);
  if (library == nullptr) Missing(BEATSYNC_MATCH_BUILTIN_SYMBOL);
  std::lock_guard<std::mutex> lock(g_builtin_mutex);
  ++g_builtin_calls;
  library(self, participant_data);
}

extern "C" void beatsync_serialised_match_builtin_key_exchange_endpoints(void* self, const void* participant_data) {
  static const MatchFunction library = LibraryDefinition(BEATSYNC_MATCH_KEY_EXCHANGE_SYMBOL);
  if (library == nullptr) Missing(BEATSYNC_MATCH_KEY_EXCHANGE_SYMBOL);
  std::lock_guard<std::mutex> lock(g_key_exchange_mutex);
  ++g_key_exchange_calls;
  library(self, participant_data);
}

namespace beatsync::dds {

SecurityMatchingGuardStatus SecurityMatchingGuard() {
  SecurityMatchingGuardStatus s;
  s.builtin_calls = g_builtin_calls.load();
  s.key_exchange_calls = g_key_exchange_calls.load();
  const struct {
    const char* symbol;
    MatchFunction ours;
  } functions[] = {{BEATSYNC_MATCH_BUILTIN_SYMBOL, &beatsync_serialised_match_builtin_endpoints},
                   {BEATSYNC_MATCH_KEY_EXCHANGE_SYMBOL, &beatsync_serialised_match_builtin_key_exchange_endpoints}};
  for (const auto& f : functions) {
    // The definition the library's calls bind to is the first in the global lookup order.
    void* bound = dlsym(RTLD_DEFAULT, f.symbol);
    if (bound != reinterpret_cast<void*>(f.ours)) {
      s.problem = std::string(f.symbol) + (bound == nullptr ? " is not exported from this program"
                                                             : " binds to the library's definition, not ours (is it "
                                                               "exported from this program?)");
      return s;
    }
    if (LibraryDefinition(f.symbol) == nullptr) {
      s.problem = std::string("this Fast DDS has no ") + f.symbol + ": the workaround does not apply to it";
      return s;
    }
  }
  s.installed = true;
  return s;
}

}  // namespace beatsync::dds
