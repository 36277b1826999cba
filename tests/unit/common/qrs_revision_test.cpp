#include "beatsync/common/qrs_revision.hpp"

#include <gtest/gtest.h>

namespace beatsync {
namespace {

TEST(QrsSequence, ARevisionReplacesTheLastAndTheCapacityDropsTheOldest) {
  QrsSequence<double> s(3);
  EXPECT_FALSE(s.Add(1.0, false));
  EXPECT_FALSE(s.Add(1.8, false));  // a large P wave taken for a QRS ...
  EXPECT_TRUE(s.Add(2.0, true));    // ... revised by its beat's QRS
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0], 1.0);
  EXPECT_DOUBLE_EQ(s.back(), 2.0);
  s.Add(3.0, false);
  EXPECT_EQ(s.dropped_oldest(), 0u);
  s.Add(4.0, false);
  EXPECT_EQ(s.dropped_oldest(), 1u);
  EXPECT_DOUBLE_EQ(s[0], 2.0);
  EXPECT_EQ(s.size(), 3u);
}

TEST(QrsSequence, ARevisionOfNothingIsAnAddition) {
  QrsSequence<int> s;
  EXPECT_FALSE(s.Add(7, true));
  EXPECT_EQ(s.size(), 1u);
}

TEST(RevisableState, ARevisionRestoresTheStateFromBeforeTheRevisedQrs) {
  RevisableState<int> beats(0);
  beats.BeforeQrs(false);
  ++*beats;  // QRS 1
  beats.BeforeQrs(false);
  ++*beats;  // QRS 2, not one
  EXPECT_EQ(*beats, 2);
  beats.BeforeQrs(true);
  ++*beats;  // QRS 2 revised: its beat counted once
  EXPECT_EQ(*beats, 2);
  beats.BeforeQrs(true);
  ++*beats;  // and revised again
  EXPECT_EQ(*beats, 2);
  beats.BeforeQrs(false);
  ++*beats;
  EXPECT_EQ(*beats, 3);
}

}  // namespace
}  // namespace beatsync
