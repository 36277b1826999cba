// Logging convention: human-readable logs go to stderr through spdlog, stamped and named;
// stdout is kept for a program's results (tables, JSON, event lines).
#pragma once

#include <spdlog/spdlog.h>

#include <cstdint>
#include <string>

namespace beatsync {

// Sets the default spdlog logger to stderr with "<time> <level> [name] message".
// level: trace, debug, info, warn, error, critical, off. Throws std::invalid_argument otherwise.
void InitLogging(const std::string& name, const std::string& level = "info");

// Whether the n-th occurrence (counted from 1) of a repeated event is logged: the first five,
// then every hundredth, so that a fault recurring at a loop's rate shows without flooding the log.
constexpr bool LogNthOccurrence(std::uint64_t n) { return n >= 1 && (n <= 5 || n % 100 == 0); }

}  // namespace beatsync
