// A control stage as a process hosts it. Each stage library gives one Stage: its flags
// (AddFlags, under a prefix), the files they name (Load) and its node (Make). A stage's own main is
// RunStageMain(); occ_composed hosts several stages with the same AddFlags()/Make() under
// their prefixes (--ff-mode, --dt-config, ...) and runs them with RunStages().
#pragma once

#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/node.h"
#include "common/robot_config.h"

namespace CLI {
class App;
}

namespace occ {

// A stage's node: its health, and the wall-clock deadline of a tick it waits on. A node
// subscribes in its constructor, on an LCM that must outlive it, each subscription with
// a queue of `queue_capacity` messages (kControlQueue; deeper in a replay).
class StageNode {
 public:
  StageNode() = default;
  StageNode(const StageNode&) = delete;  // it subscribed with `this`
  StageNode& operator=(const StageNode&) = delete;
  virtual ~StageNode() = default;
  virtual const HealthCounters& counters() const = 0;
  // Handles what waits on a deadline that has passed at monotonic time `now_us`.
  virtual void OnWall(int64_t /*now_us*/) {}
  // Monotonic time at which OnWall() must run next, or -1.
  virtual int64_t deadline_us() const { return -1; }
};

class Stage {
 public:
  virtual ~Stage() = default;
  // The stage's name in OCC_HEALTH and in logs ("planar_control", "feedforward", ...).
  virtual std::string name() const = 0;
  // Adds the stage's flags to `app` as --<prefix><flag> ("" in the stage's own main).
  virtual void AddFlags(CLI::App& app, const std::string& prefix) = 0;
  // Loads and checks the stage's files (config, calibration) with the robot's numbers.
  // Throws ConfigError naming file, key and value.
  virtual void Load(const RobotConfig& robot) = 0;
  // Builds the node from what Load() read, on `lcm` (which must outlive it) with `queue`
  // as each subscription's capacity.
  virtual std::unique_ptr<StageNode> Make(lcm::LCM& lcm, int queue) const = 0;
};

// The main of a one-stage node: --lcm-url, --robot, --lcm-queue and the stage's flags;
// runs the node until SIGINT/SIGTERM. Exit 2 on a bad config, 1 if LCM cannot open.
int RunStageMain(Stage& stage, const std::string& about, int argc, char** argv);

// Runs the hosted nodes on one LCM until stopped: each one's deadlines, and OCC_HEALTH
// for each under its name and for the process under `process_name`.
int RunStages(lcm::LCM& lcm, const std::string& process_name,
              const std::vector<std::pair<std::string, StageNode*>>& nodes);

}  // namespace occ
