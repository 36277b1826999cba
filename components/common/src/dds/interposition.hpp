#pragma once
// What the workarounds for Fast DDS 2.9.1 share (security_matching_guard.cpp,
// security_session_keys.cpp): each defines one of the library's own symbols, exported from the
// program, so that the library's calls through its procedure linkage table reach ours first;
// ours then runs the library's definition.
#include <string>

namespace beatsync::dds::interposition {

// The library's own definition of `symbol`: the next one after ours in the lookup order, or
// nullptr.
void* LibraryDefinition(const char* symbol);

// LibraryDefinition(symbol), or, where there is none, says so on stderr and aborts. Only the
// library calls our definitions; if it did, it has the symbol, so reaching the abort means the
// process mixes libraries, and skipping the call silently would hide it.
void* LibraryDefinitionOrAbort(const char* symbol);

// Empty when the library's calls to `symbol` reach `ours` and the library has a definition of
// its own to run; else why not.
std::string Problem(const char* symbol, const void* ours);

}  // namespace beatsync::dds::interposition
