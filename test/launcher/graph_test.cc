#include "launcher/graph.h"

#include <gtest/gtest.h>

#include "common/config.h"

namespace occ::launch {
namespace {

TEST(Graph, ParsesNodesInStartOrderWithDefaults) {
  const Graph g = ParseGraph(
      "name: g\nnodes:\n"
      "  - {name: sim, command: occ_sim --track t.yaml, simulator: true}\n"
      "  - {name: dt, command: occ_drivetrain, restart: always, host: robot}\n",
      "g.yaml");
  ASSERT_EQ(g.nodes.size(), 2u);
  EXPECT_EQ(g.nodes[0].command, (std::vector<std::string>{"occ_sim", "--track", "t.yaml"}));
  EXPECT_TRUE(g.HasSimulator());
  EXPECT_EQ(g.nodes[1].restart, Restart::kAlways);
  EXPECT_EQ(g.nodes[1].host, "robot");
  EXPECT_DOUBLE_EQ(g.nodes[1].stop_timeout_s, 7.0);  // procman's default
  EXPECT_EQ(g.lcm_url, "udpm://239.255.76.67:7667?ttl=0");
}

TEST(Graph, RejectsUnknownKeysBadPoliciesAndDuplicateNames) {
  EXPECT_THROW(ParseGraph("name: g\nnodes:\n  - {name: a, command: x, restrat: always}\n", "g"),
               ConfigError);
  EXPECT_THROW(ParseGraph("name: g\nnodes:\n  - {name: a, command: x, restart: sometimes}\n", "g"),
               ConfigError);
  try {
    ParseGraph("name: g\nnodes:\n  - {name: a, command: x}\n  - {name: a, command: y}\n", "g.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "g.yaml: nodes[1].name: value 'a' is used twice");
  }
}

TEST(Graph, ExpandsRunDirRepoAndBuild) {
  EXPECT_EQ(Expand({"x", "${RUN_DIR}/a.log", "${REPO}/config/${BUILD}"}, "/r", "/src", "/b"),
            (std::vector<std::string>{"x", "/r/a.log", "/src/config//b"}));
}

TEST(Graph, OccShareIsAnotherNameForRepoAtSpawnTime) {
  const Graph g = ParseGraph(
      "name: g\nvars:\n  ROBOT: ${OCC_SHARE}/config/robot.yaml\n"
      "nodes:\n  - name: a\n    command: x --robot ${ROBOT} --config ${REPO}/config/a.yaml\n",
      "g.yaml");
  EXPECT_EQ(Expand(g.nodes.at(0).command, "/r", "/usr/share/occ", "/b"),
            (std::vector<std::string>{"x", "--robot", "/usr/share/occ/config/robot.yaml",
                                      "--config", "/usr/share/occ/config/a.yaml"}));
}

TEST(Graph, VariablesSelectModesAndDisableNodes) {
  const std::string yaml =
      "name: g\nvars: {FF: 'true', MODE: exact}\nnodes:\n"
      "  - name: ff\n"
      "    command: occ_feedforward --mode ${MODE} --log ${RUN_DIR}/x\n"
      "    enabled: ${FF}\n"
      "  - {name: dt, command: occ_drivetrain}\n";
  const Graph on = ParseGraph(yaml, "g.yaml");
  ASSERT_EQ(on.nodes.size(), 2u);
  EXPECT_EQ(on.nodes[0].command, (std::vector<std::string>{"occ_feedforward", "--mode", "exact",
                                                           "--log", "${RUN_DIR}/x"}));
  const Graph off = ParseGraph(yaml, "g.yaml", {{"FF", "false"}});
  ASSERT_EQ(off.nodes.size(), 1u);
  EXPECT_EQ(off.nodes[0].name, "dt");
  EXPECT_THROW(ParseGraph(yaml, "g.yaml", {{"NOPE", "1"}}), ConfigError);
  EXPECT_THROW(ParseGraph("name: g\nnodes:\n  - name: a\n    command: x ${UNDECLARED}\n", "g"),
               ConfigError);
}

// A --set value is substituted into parsed strings, never into the YAML text: YAML in it
// adds no node and no key, and spaces in it add no argument.
TEST(Graph, SetValuesCannotAddNodesKeysOrArguments) {
  const std::string yaml =
      "name: g\nvars: {MODE: exact, ON: 'true'}\nnodes:\n"
      "  - name: ff\n"
      "    command: occ_feedforward --mode ${MODE}\n"
      "    enabled: ${ON}\n";
  const std::string evil = "exact\n  - name: evil\n    command: rm -rf /tmp/x";
  const Graph g = ParseGraph(yaml, "g.yaml", {{"MODE", evil}});
  ASSERT_EQ(g.nodes.size(), 1u);
  EXPECT_EQ(g.nodes[0].command, (std::vector<std::string>{"occ_feedforward", "--mode", evil}));
  const Graph spaced = ParseGraph(yaml, "g.yaml", {{"MODE", "exact --config /etc/passwd"}});
  EXPECT_EQ(spaced.nodes[0].command.size(), 3u);
  EXPECT_EQ(spaced.nodes[0].command[2], "exact --config /etc/passwd");
  // A value that is not a boolean where one is needed is a clear error, not YAML.
  EXPECT_THROW(ParseGraph(yaml, "g.yaml", {{"ON", "true\n    restart: always"}}), ConfigError);
}

TEST(Graph, RestartBackoffLimitAndRequiredParseWithDefaults) {
  const Graph d = ParseGraph("name: g\nnodes:\n  - {name: a, command: x}\n", "g");
  EXPECT_DOUBLE_EQ(d.nodes[0].restart_delay_s, 0.1);
  EXPECT_DOUBLE_EQ(d.nodes[0].max_restart_delay_s, 5.0);
  EXPECT_EQ(d.nodes[0].max_restarts, 5);
  EXPECT_DOUBLE_EQ(d.nodes[0].restart_window_s, 60.0);
  EXPECT_FALSE(d.nodes[0].required);
  const Graph g = ParseGraph(
      "name: g\nnodes:\n  - {name: a, command: x, restart_delay_s: 0.5, max_restart_delay_s: 2,"
      " max_restarts: 3, restart_window_s: 10, required: true}\n",
      "g");
  EXPECT_DOUBLE_EQ(g.nodes[0].restart_delay_s, 0.5);
  EXPECT_DOUBLE_EQ(g.nodes[0].max_restart_delay_s, 2.0);
  EXPECT_EQ(g.nodes[0].max_restarts, 3);
  EXPECT_TRUE(g.nodes[0].required);
  EXPECT_THROW(ParseGraph("name: g\nnodes:\n  - {name: a, command: x, restart_delay_s: 1,"
                          " max_restart_delay_s: 0.5}\n",
                          "g"),
               ConfigError);
  const Graph robot = LoadGraph("config/graphs/robot.yaml");
  for (const NodeSpec& n : robot.nodes) {
    EXPECT_EQ(n.required, n.name == "motor_bridge" || n.name == "drivetrain") << n.name;
  }
}

TEST(Graph, ShippedGraphsLoad) {
  for (const char* f : {"config/graphs/sim.yaml", "config/graphs/sim_composed.yaml",
                        "config/graphs/robot.yaml", "config/graphs/base_station.yaml"}) {
    EXPECT_NO_THROW(LoadGraph(f)) << f;
  }
}

}  // namespace
}  // namespace occ::launch
