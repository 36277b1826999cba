#include "interposition.hpp"

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>

namespace beatsync::dds::interposition {

void* LibraryDefinition(const char* symbol) { return dlsym(RTLD_NEXT, symbol); }

void* LibraryDefinitionOrAbort(const char* symbol) {
  void* library = LibraryDefinition(symbol);
  if (library != nullptr) return library;
  const char* why = dlerror();
  std::fprintf(stderr, "beatsync: Fast DDS's %s is not found (dlsym: %s); stopping\n", symbol,
               why != nullptr ? why : "no such symbol");
  std::abort();
}

std::string Problem(const char* symbol, const void* ours) {
  // The definition the library's calls bind to is the first in the global lookup order.
  void* bound = dlsym(RTLD_DEFAULT, symbol);
  if (bound != ours)
    return std::string(symbol) + (bound == nullptr ? " is not exported from this program"
                                                   : " binds to the library's definition, not ours (is it exported "
                                                     "from this program?)");
  if (LibraryDefinition(symbol) == nullptr)
    return std::string("this Fast DDS has no ") + symbol + ": the workaround does not apply to it";
  return "";
}

}  // namespace beatsync::dds::interposition
