// WriterAuthority: only the named writers, and only under their own names.
#include "beatsync/common/writer_authority.hpp"

#include <gtest/gtest.h>

namespace beatsync {
namespace {

const WriterAuthority kControllers({"controller-primary", "controller-backup"});

TEST(WriterAuthority, TheNamedControllersUnderTheirOwnNamesAreAccepted) {
  EXPECT_EQ(kControllers.Refusal("controller-primary", "controller-primary"), std::nullopt);
  EXPECT_EQ(kControllers.Refusal("controller-backup", "controller-backup"), std::nullopt);
}

TEST(WriterAuthority, AStrangersParticipantIsRefusedWhateverItsSamplesClaim) {
  const auto r = kControllers.Refusal("intruder", "controller-primary");
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->find("'intruder' is not one of the writers the system names (controller-primary, controller-backup)"),
            std::string::npos)
      << *r;
}

TEST(WriterAuthority, ANamedParticipantClaimingAnotherSourceIsRefused) {
  const auto r = kControllers.Refusal("controller-backup", "controller-primary");
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->find("claiming source_id 'controller-primary'"), std::string::npos) << *r;
}

TEST(WriterAuthority, AnUndiscoveredWriterIsRefused) {
  EXPECT_TRUE(kControllers.Refusal("", "controller-primary").has_value());
}

TEST(WriterAuthority, NobodyNamedMeansNobodyAccepted) {
  EXPECT_TRUE(WriterAuthority({}).Refusal("controller-primary", "controller-primary").has_value());
}

}  // namespace
}  // namespace beatsync
