// The tick clock: dt from the messages' own utimes, and the one bound on how far a time may
// be off the newest tick (ahead: refused; behind: a new epoch).
#include "common/tick_clock.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace occ {
namespace {

constexpr int64_t kHourUs = 3600000000;

TEST(TickClock, ForgedFarFutureTickCostsOneClampedStepAndTheRealTicksGoOn) {
  TickClock clock(0.05);
  EXPECT_EQ(clock.Advance(1000000), 0.0);
  EXPECT_DOUBLE_EQ(clock.Advance(1002000), 0.002);
  EXPECT_DOUBLE_EQ(clock.Advance(1004000 + kHourUs), 0.05);  // forged: clamped
  EXPECT_EQ(clock.Advance(1004000), 0.0);                    // behind it: no step back
  EXPECT_DOUBLE_EQ(clock.Advance(1006000), 0.002);           // and followed from here
}

TEST(TickTimes, OnlyMoreThanTheBoundAheadOfTheNewestTickIsFarFuture) {
  const int64_t newest = 5000000;
  EXPECT_FALSE(InFarFuture(newest + kMaxFutureUs, newest));
  EXPECT_TRUE(InFarFuture(newest + kMaxFutureUs + 1, newest));
  EXPECT_TRUE(InFarFuture(newest + kHourUs, newest));
  EXPECT_FALSE(InFarFuture(0, newest));             // behind is not ahead
  EXPECT_FALSE(InFarFuture(newest + kHourUs, -1));  // no tick yet: nothing to judge by
  EXPECT_TRUE(InFarFuture(std::numeric_limits<int64_t>::max(), 0));
}

TEST(TickTimes, OnlyMoreThanTheBoundBehindTheNewestTickStartsANewEpoch) {
  const int64_t newest = 5000000;
  EXPECT_FALSE(StartsNewEpoch(newest - kMaxFutureUs, newest));
  EXPECT_TRUE(StartsNewEpoch(newest - kMaxFutureUs - 1, newest));
  EXPECT_TRUE(StartsNewEpoch(0, newest));  // a respawned simulator counts from 0 again
  EXPECT_TRUE(StartsNewEpoch(newest, newest + kHourUs));  // after a forged far-future tick
  EXPECT_FALSE(StartsNewEpoch(newest + 2000, newest));
  EXPECT_FALSE(StartsNewEpoch(0, -1));  // the first tick
  EXPECT_TRUE(StartsNewEpoch(std::numeric_limits<int64_t>::min(), 0));
}

}  // namespace
}  // namespace occ
