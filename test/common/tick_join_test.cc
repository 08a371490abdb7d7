#include "common/tick_join.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace occ {
namespace {

// Records what a node would see: "t<seq>" for a handled tick, "i<seq>" for a delivered
// input, "m<seq>" for a tick handled without its required input.
struct Trace {
  std::vector<std::string> events;
  std::string str() const {
    std::string s;
    for (const std::string& e : events) s += (s.empty() ? "" : " ") + e;
    return s;
  }
};

struct Fixture {
  explicit Fixture(const TickJoinOptions& options)
      : join(
            options, [this](const int& seq) { trace.events.push_back("t" + std::to_string(seq)); },
            [this](int64_t seq, Missing) { trace.events.push_back("m" + std::to_string(seq)); }) {}
  void Tick(int seq, int64_t now_us = 0) { join.AddTick(seq, seq, now_us); }
  void Input(int seq, bool required = true, int64_t now_us = 0) {
    join.AddInput(
        seq, required, [this, seq] { trace.events.push_back("i" + std::to_string(seq)); }, now_us);
  }
  Trace trace;
  TickJoin<int> join;
};

TickJoinOptions Lockstep(double wait_s) {
  TickJoinOptions o;
  o.wait_s = wait_s;
  return o;
}

TEST(TickJoin, InputThatComesBeforeItsTickIsHandedOverJustBeforeIt) {
  Fixture f(Lockstep(0.05));
  f.Input(1);
  f.Input(2);
  f.Tick(1);
  f.Tick(2);
  EXPECT_EQ(f.trace.str(), "i1 t1 i2 t2");
}

TEST(TickJoin, TickWaitsForItsInputWhicheverComesFirst) {
  Fixture a(Lockstep(0.05)), b(Lockstep(0.05));
  a.Tick(1);
  a.Input(1);
  b.Input(1);
  b.Tick(1);
  EXPECT_EQ(a.trace.str(), "i1 t1");
  EXPECT_EQ(b.trace.str(), a.trace.str());
}

TEST(TickJoin, ExpiredWaitHandlesTheTickAndLeavesSyncUntilTheInputCatchesUp) {
  Fixture f(Lockstep(0.05));
  f.Tick(1, 0);
  EXPECT_EQ(f.join.deadline_us(), 50000);
  f.join.OnWall(49999);
  EXPECT_EQ(f.trace.str(), "");
  f.join.OnWall(50000);
  EXPECT_EQ(f.trace.str(), "m1 t1");
  EXPECT_FALSE(f.join.synced());
  f.Tick(2, 60000);  // out of sync: not waited for
  EXPECT_EQ(f.trace.str(), "m1 t1 t2");
  f.Input(2, true, 61000);  // late, for the newest handled tick: in sync again
  EXPECT_TRUE(f.join.synced());
  f.Tick(3, 62000);
  EXPECT_EQ(f.trace.str(), "m1 t1 t2 i2");
  f.Input(3, true, 63000);
  EXPECT_EQ(f.trace.str(), "m1 t1 t2 i2 i3 t3");
  EXPECT_EQ(f.join.counters().missing, 1);
}

TEST(TickJoin, NewerTickReleasesTheWaitingOneUnlessTicksQueue) {
  Fixture f(Lockstep(-1.0));  // no deadline: wait until the next tick
  f.Tick(1);
  f.Tick(2);
  EXPECT_EQ(f.trace.str(), "m1 t1");
  EXPECT_EQ(f.join.deadline_us(), -1);

  TickJoinOptions queued = Lockstep(0.05);
  queued.queue_ticks = true;
  Fixture q(queued);
  q.Tick(1);
  q.Tick(2);
  EXPECT_EQ(q.trace.str(), "");
  EXPECT_EQ(q.join.waiting(), 2u);
  q.Input(1);
  q.Input(2);
  EXPECT_EQ(q.trace.str(), "i1 t1 i2 t2");
}

TEST(TickJoin, LagOneTickWaitsForTheInputOfTheTickHandledBefore) {
  TickJoinOptions o = Lockstep(0.05);
  o.lag = 1;
  o.queue_ticks = true;
  Fixture f(o);
  f.Tick(1);  // the first tick has nothing before it
  f.Tick(2);
  f.Tick(3);
  EXPECT_EQ(f.trace.str(), "t1");
  f.Input(1);  // answers tick 1: delivered at once, and tick 2 may go
  EXPECT_EQ(f.trace.str(), "t1 i1 t2");
  f.Input(2);
  EXPECT_EQ(f.trace.str(), "t1 i1 t2 i2 t3");
}

TEST(TickJoin, UntiedInputIsDeliveredAtOnceAndNeverWaitedFor) {
  TickJoinOptions o = Lockstep(0.05);
  o.synced_at_start = false;
  Fixture f(o);
  f.Tick(1);
  EXPECT_EQ(f.trace.str(), "t1");  // not in sync at start: no wait
  f.Input(1);                      // a tied input brings the join into sync
  f.Tick(2);
  EXPECT_EQ(f.trace.str(), "t1 i1");
  f.Input(-1);  // an untied one (wall clock) takes it out of sync again
  EXPECT_EQ(f.trace.str(), "t1 i1 i-1 t2");
  f.Tick(3);
  EXPECT_EQ(f.trace.str(), "t1 i1 i-1 t2 t3");
}

TEST(TickJoin, OptionalInputsNeverHoldATick) {
  Fixture f(Lockstep(-1.0));
  f.Input(2, false);  // e.g. an announcement made at tick 2
  f.Input(1);
  f.Tick(1);
  f.Input(2);
  f.Tick(2);
  EXPECT_EQ(f.trace.str(), "i1 t1 i2 i2 t2");
}

TEST(TickJoin, RestartedTickSourceStartsANewEpoch) {
  Fixture f(Lockstep(0.05));
  f.Input(5);
  f.Tick(5);
  f.Tick(6);
  f.Input(7, false);  // held for a tick 7 that the old epoch never reaches
  f.Tick(0);          // the source restarted: tick 6 goes without its input, 7's input is dropped
  EXPECT_EQ(f.trace.str(), "i5 t5 m6 t6");
  EXPECT_EQ(f.join.counters().restarts, 1);
  EXPECT_EQ(f.join.counters().dropped, 1);
  f.Input(0);
  EXPECT_EQ(f.trace.str(), "i5 t5 m6 t6 i0 t0");
}

TEST(TickJoin, ALaterInputReleasesATickWhoseOwnInputIsLost) {
  Fixture f(Lockstep(0.05));
  f.Tick(1);
  f.Input(2);  // the input of tick 1 is not coming: tick 1 goes, tick 2's input waits
  EXPECT_EQ(f.trace.str(), "t1");
  f.Tick(2);
  EXPECT_EQ(f.trace.str(), "t1 i2 t2");
}

TEST(TickJoin, HeldInputsAreBounded) {
  TickJoinOptions o = Lockstep(0.05);
  o.max_held = 2;
  Fixture f(o);
  f.Input(1);
  f.Input(2);
  f.Input(3);  // drops the oldest
  EXPECT_EQ(f.join.counters().dropped, 1);
  f.Tick(1);  // its input was dropped; a later one has come, so it does not wait
  f.Tick(2);
  EXPECT_EQ(f.trace.str(), "t1 i2 t2");
}

TEST(TickJoin, ZeroWaitNeverHoldsATick) {
  Fixture f(Lockstep(0.0));
  f.Tick(1);
  EXPECT_EQ(f.trace.str(), "t1");
  EXPECT_EQ(f.join.deadline_us(), -1);
}

}  // namespace
}  // namespace occ
