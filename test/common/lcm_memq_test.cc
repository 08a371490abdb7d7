// In-process LCM on memq://: a typed message round-trips, in order and without loss.
// (memq ignores the subscription queue capacity; udpm honours it.)
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include "common/node.h"
#include "occ/wheel_speeds_t.hpp"

namespace occ {
namespace {

wheel_speeds_t Speeds(int64_t seq) {
  wheel_speeds_t w{};
  w.utime = seq * 2000;
  w.seq = seq;
  w.stage = "plan";
  for (int i = 0; i < 4; ++i) w.speed_m_s[i] = 0.01 * (i + 1) + seq;
  w.enable = true;
  return w;
}

TEST(LcmMemq, TypedMessageRoundTripsInProcess) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  std::vector<wheel_speeds_t> got;
  Subscribe<wheel_speeds_t>(lcm, channel::kWheelPlan, 10,
                            [&](const wheel_speeds_t& m) { got.push_back(m); });
  const wheel_speeds_t sent = Speeds(7);
  lcm.publish(channel::kWheelPlan, &sent);
  ASSERT_GT(lcm.handleTimeout(100), 0);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].seq, 7);
  EXPECT_EQ(got[0].stage, "plan");
  EXPECT_DOUBLE_EQ(got[0].speed_m_s[3], sent.speed_m_s[3]);
}

TEST(LcmMemq, DeliversEveryMessageInPublishOrder) {
  lcm::LCM lcm("memq://");
  std::vector<int64_t> seqs;
  Subscribe<wheel_speeds_t>(lcm, channel::kWheelPlan, kControlQueue,
                            [&](const wheel_speeds_t& m) { seqs.push_back(m.seq); });
  for (int64_t s = 1; s <= 5; ++s) {
    const wheel_speeds_t w = Speeds(s);
    lcm.publish(channel::kWheelPlan, &w);
  }
  while (lcm.handleTimeout(20) > 0) {
  }
  EXPECT_EQ(seqs, (std::vector<int64_t>{1, 2, 3, 4, 5}));
}

TEST(LcmUrl, FlagBeatsEnvironmentBeatsLoopbackDefault) {
  setenv("LCM_DEFAULT_URL", "memq://", 1);
  EXPECT_EQ(ResolveLcmUrl("udpm://239.255.76.67:7667?ttl=0"), "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(ResolveLcmUrl(""), "memq://");
  unsetenv("LCM_DEFAULT_URL");
  EXPECT_EQ(ResolveLcmUrl(""), kDefaultLcmUrl);
}

}  // namespace
}  // namespace occ
