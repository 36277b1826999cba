#include "beatsync/common/node.hpp"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <optional>
#include <string>

namespace beatsync {
namespace {

// Sets BEATSYNC_DOMAIN for one scope and puts back what was there.
class DomainEnv {
 public:
  explicit DomainEnv(const char* value) {
    if (const char* v = std::getenv("BEATSYNC_DOMAIN")) before_ = v;
    if (value)
      setenv("BEATSYNC_DOMAIN", value, 1);
    else
      unsetenv("BEATSYNC_DOMAIN");
  }
  ~DomainEnv() {
    if (before_)
      setenv("BEATSYNC_DOMAIN", before_->c_str(), 1);
    else
      unsetenv("BEATSYNC_DOMAIN");
  }

 private:
  std::optional<std::string> before_;
};

std::string DomainError(const char* value) {
  DomainEnv env(value);
  try {
    DefaultDomain();
  } catch (const CLI::ValidationError& e) {
    return e.what();
  }
  return "";
}

TEST(DefaultDomain, TakesBeatsyncDomainAndZeroWhenUnset) {
  {
    DomainEnv env(nullptr);
    EXPECT_EQ(DefaultDomain(), 0);
  }
  DomainEnv env("232");
  EXPECT_EQ(DefaultDomain(), 232);
}

TEST(DefaultDomain, ADomainFastDdsCannotUseOrNoNumberIsAnErrorNamingTheVariable) {
  for (const char* bad : {"233", "1710", "-1", "99999999999"}) {
    const std::string e = DomainError(bad);
    EXPECT_NE(e.find("BEATSYNC_DOMAIN"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find(bad), std::string::npos) << bad << ": " << e;
  }
  EXPECT_NE(DomainError("1710").find("0..232"), std::string::npos);
  EXPECT_NE(DomainError("12a").find("not an integer"), std::string::npos);
}

}  // namespace
}  // namespace beatsync
