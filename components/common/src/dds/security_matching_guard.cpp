#include "beatsync/common/dds/security_matching_guard.hpp"

#include <atomic>
#include <mutex>
#include <utility>

#include "interposition.hpp"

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

MatchFunction LibraryMatch(const char* symbol) {
  return reinterpret_cast<MatchFunction>(beatsync::dds::interposition::LibraryDefinitionOrAbort(symbol));
}

// One lock per function: each guards its own pair of proxies, and the two run on different
// threads holding different endpoint locks (discovery's, and the authentication reader's), so
// one lock for both could deadlock.
std::mutex g_builtin_mutex;
std::mutex g_key_exchange_mutex;
std::atomic<std::uint64_t> g_builtin_calls{0};
std::atomic<std::uint64_t> g_key_exchange_calls{0};

}  // namespace

extern "C" void beatsync_serialised_match_builtin_endpoints(void* self, const void* participant_data) {
  static const MatchFunction library = LibraryMatch(BEATSYNC_MATCH_BUILTIN_SYMBOL);
  std::lock_guard<std::mutex> lock(g_builtin_mutex);
  ++g_builtin_calls;
  library(self, participant_data);
}

extern "C" void beatsync_serialised_match_builtin_key_exchange_endpoints(void* self, const void* participant_data) {
  static const MatchFunction library = LibraryMatch(BEATSYNC_MATCH_KEY_EXCHANGE_SYMBOL);
  std::lock_guard<std::mutex> lock(g_key_exchange_mutex);
  ++g_key_exchange_calls;
  library(self, participant_data);
}

namespace beatsync::dds {

SecurityMatchingGuardStatus SecurityMatchingGuard() {
  SecurityMatchingGuardStatus s;
  s.builtin_calls = g_builtin_calls.load();
  s.key_exchange_calls = g_key_exchange_calls.load();
  for (const auto& [symbol, ours] :
       {std::pair<const char*, const void*>{BEATSYNC_MATCH_BUILTIN_SYMBOL,
                                            reinterpret_cast<const void*>(&beatsync_serialised_match_builtin_endpoints)},
        {BEATSYNC_MATCH_KEY_EXCHANGE_SYMBOL,
         reinterpret_cast<const void*>(&beatsync_serialised_match_builtin_key_exchange_endpoints)}}) {
    s.problem = interposition::Problem(symbol, ours);
    if (!s.problem.empty()) return s;
  }
  s.installed = true;
  return s;
}

}  // namespace beatsync::dds
