// occ_measure's summary (tools::ToJson) is valid JSON whatever the paths and measures hold:
// strings escaped, NaN written as null.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "tools/run_measures.h"

namespace occ::tools {
namespace {

TEST(RunJson, PathWithQuoteAndBackslashAndNanMeasureParse) {
  RunReport r;
  r.log_file = "out/runs/a \"quoted\" run\\with\\backslashes/run.lcmlog";
  r.track_file = "sim/tracks/tab\there.yaml";
  r.ticks = 12;
  r.sim_time_s = 0.024;
  r.slip = NAN;
  EdgeReport e;
  e.kind = "concave";
  e.gamma_deg = 90.0;
  e.measured = true;
  e.torque.fight_nm = NAN;
  e.spring_peak_nm = INFINITY;
  e.torque.edge_peak_nm = 0.125;
  r.edges.push_back(e);
  r.edges.push_back(EdgeReport{});

  const nlohmann::json j = nlohmann::json::parse(ToJson(r));
  EXPECT_EQ(j.at("log").get<std::string>(), r.log_file);
  EXPECT_EQ(j.at("track").get<std::string>(), r.track_file);
  EXPECT_EQ(j.at("ticks").get<int64_t>(), 12);
  EXPECT_TRUE(j.at("slip_percent").is_null());
  const nlohmann::json& edge = j.at("edges").at(0);
  EXPECT_TRUE(edge.at("fight_torque_nm").is_null());
  EXPECT_TRUE(edge.at("spring_peak_torque_nm").is_null());
  EXPECT_DOUBLE_EQ(edge.at("peak_torque_nm").get<double>(), 0.125);
  EXPECT_EQ(edge.at("kind").get<std::string>(), "concave");
  // An edge the run does not cover has no measures.
  EXPECT_FALSE(j.at("edges").at(1).at("measured").get<bool>());
  EXPECT_FALSE(j.at("edges").at(1).contains("peak_torque_nm"));
}

}  // namespace
}  // namespace occ::tools
