#include "beatsync/controller/ownership_return.hpp"

#include <gtest/gtest.h>

#include "beatsync/robot/supervisor.hpp"

namespace beatsync::control {
namespace {

TEST(OwnershipReturn, OwnsAtOnceWhenNoOtherControllerCommandsTheRobot) {
  OwnershipReturn none("controller-primary", {});
  EXPECT_TRUE(none.OnState("", 0.0));
  OwnershipReturn self("controller-primary", {});
  EXPECT_TRUE(self.OnState("controller-primary", 0.3));
}

TEST(OwnershipReturn, TakesTheCommandBackOnlyAfterAgreeCyclesInARowAgree) {
  OwnershipReturnConfig c;
  c.agree_cycles = 3;
  c.tolerance_a = 0.1;
  OwnershipReturn o("controller-primary", c);
  EXPECT_FALSE(o.OnState("controller-backup", 1.0));  // no own command yet to compare
  for (int i = 0; i < 2; ++i) {
    o.OnOwnCommand(1.05);
    EXPECT_FALSE(o.OnState("controller-backup", 1.0));
  }
  o.OnOwnCommand(1.5);  // one that disagrees starts the count again
  EXPECT_FALSE(o.OnState("controller-backup", 1.0));
  EXPECT_EQ(o.agreeing(), 0);
  for (int i = 0; i < 2; ++i) {
    o.OnOwnCommand(0.95);
    EXPECT_FALSE(o.OnState("controller-backup", 1.0));
  }
  o.OnOwnCommand(1.0);
  EXPECT_TRUE(o.OnState("controller-backup", 1.0));
  o.OnOwnCommand(9.0);
  EXPECT_TRUE(o.OnState("controller-backup", 1.0)) << "once owning, it stays";
}

TEST(FeedbackTurn, ThePrimaryWritesBeforeTheRobotHasAppliedAnyControllersCommand) {
  FeedbackTurn primary("controller-primary", true), backup("controller-backup", false);
  for (const char* source : {"", robot::kOwnCommandSource}) {
    EXPECT_TRUE(primary.OnState(source)) << source;
    EXPECT_FALSE(backup.OnState(source)) << source;
  }
}

TEST(FeedbackTurn, TheControllerWhoseCommandWasAppliedWritesAlsoWhileTheRobotRetracts) {
  FeedbackTurn primary("controller-primary", true), backup("controller-backup", false);
  // The standby took over; then the robot retracted on its own loop.
  for (const char* source : {"controller-backup", robot::kOwnCommandSource, robot::kOwnCommandSource}) {
    EXPECT_FALSE(primary.OnState(source)) << source;
    EXPECT_TRUE(backup.OnState(source)) << source;
  }
  EXPECT_EQ(backup.last_controller(), "controller-backup");
  // The command passed back to the primary.
  EXPECT_TRUE(primary.OnState("controller-primary"));
  EXPECT_FALSE(backup.OnState("controller-primary"));
  EXPECT_TRUE(primary.OnState(robot::kExcitationCommandSource));
  EXPECT_FALSE(backup.OnState(robot::kExcitationCommandSource));
}

TEST(FeedbackTurn, OnlyTheRobotsOwnSourcesAreNotWriters) {
  EXPECT_TRUE(robot::IsRobotsOwnCommandSource(robot::kOwnCommandSource));
  EXPECT_TRUE(robot::IsRobotsOwnCommandSource(robot::kExcitationCommandSource));
  EXPECT_FALSE(robot::IsRobotsOwnCommandSource("controller-backup"));
  EXPECT_FALSE(robot::IsRobotsOwnCommandSource(""));
}

}  // namespace
}  // namespace beatsync::control
