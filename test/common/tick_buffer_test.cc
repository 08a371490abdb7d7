#include "common/tick_buffer.h"

#include <gtest/gtest.h>

#include <vector>

namespace occ {
namespace {

TEST(TickBuffer, CombinesTheMessageOfTheSameTickWhenTheNextOneOvertakes) {
  TickBuffer<int> states;
  std::vector<int> used;
  // Wheel state 5 and 6 both arrive before the set-points of tick 5.
  ASSERT_TRUE(states.Push(5, 50));
  ASSERT_TRUE(states.Push(6, 60));
  EXPECT_EQ(states.TakeUpTo(5, [&](const int& m) { used.push_back(m); }), 1);
  EXPECT_EQ(used, (std::vector<int>{50}));
  EXPECT_EQ(states.TakeUpTo(6, [&](const int& m) { used.push_back(m); }), 1);
  EXPECT_EQ(used, (std::vector<int>{50, 60}));
}

TEST(TickBuffer, HandsOverSkippedTicksInOrderAndRejectsOldOnes) {
  TickBuffer<int> states;
  std::vector<int> used;
  states.Push(1, 10);
  states.Push(2, 20);
  states.Push(3, 30);
  states.TakeUpTo(3, [&](const int& m) { used.push_back(m); });
  EXPECT_EQ(used, (std::vector<int>{10, 20, 30}));
  EXPECT_FALSE(states.Push(2, 21));  // older than what was taken
  EXPECT_FALSE(states.Push(3, 31));
  EXPECT_TRUE(states.Push(4, 40));
  EXPECT_FALSE(states.Push(4, 41));  // duplicate
}

TEST(TickBuffer, KeepsAtMostItsCapacity) {
  TickBuffer<int> states(3);
  for (int s = 0; s < 10; ++s) states.Push(s, s);
  EXPECT_EQ(states.size(), 3u);
  std::vector<int> used;
  states.TakeUpTo(100, [&](const int& m) { used.push_back(m); });
  EXPECT_EQ(used, (std::vector<int>{7, 8, 9}));
}

}  // namespace
}  // namespace occ
