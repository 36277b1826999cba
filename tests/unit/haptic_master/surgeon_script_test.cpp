#include "beatsync/haptic_master/surgeon_script.hpp"

#include <gtest/gtest.h>

namespace beatsync::haptic {
namespace {

TEST(SurgeonScript, MinimumJerkMovesAndHolds) {
  SurgeonScript s({-20.0, {{1.0, -4.0, 2.0}, {10.0, -2.0, 1.0}}});
  EXPECT_DOUBLE_EQ(s.OffsetMm(0.5), -20.0);
  EXPECT_DOUBLE_EQ(s.OffsetMm(2.0), -12.0);  // half-way in time is half-way in distance
  EXPECT_DOUBLE_EQ(s.OffsetMm(3.0), -4.0);
  EXPECT_DOUBLE_EQ(s.OffsetMm(9.0), -4.0);
  EXPECT_DOUBLE_EQ(s.OffsetMm(20.0), -2.0);
  EXPECT_DOUBLE_EQ(s.VelocityMmS(1.0), 0.0);   // starts and ends at rest
  EXPECT_DOUBLE_EQ(s.VelocityMmS(3.0), 0.0);
  EXPECT_NEAR(s.VelocityMmS(2.0), 16.0 * 1.875 / 2.0, 1e-12);  // peak speed 1.875 x mean
}

}  // namespace
}  // namespace beatsync::haptic
