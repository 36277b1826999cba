#include "beatsync/common/logging.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace beatsync {
namespace {

TEST(LogNthOccurrence, TheFirstFiveThenEveryHundredth) {
  std::vector<std::uint64_t> logged;
  for (std::uint64_t n = 0; n <= 1000; ++n)
    if (LogNthOccurrence(n)) logged.push_back(n);
  EXPECT_EQ(logged, (std::vector<std::uint64_t>{1, 2, 3, 4, 5, 100, 200, 300, 400, 500, 600, 700, 800, 900, 1000}));
  EXPECT_FALSE(LogNthOccurrence(0)) << "nothing has happened yet";
  static_assert(LogNthOccurrence(1), "usable where a constant is needed");
}

}  // namespace
}  // namespace beatsync
