// In-process composition of the control cascade with the physics simulator: the real
// stage libraries, called the way their nodes call them, one tick at a time.
//
//   Simulator::Step --motor_state_t (seq k)--> DrivetrainManager --wheel_state_t-->
//   PlanarController (mission command) --plan--> [FeedforwardController] --ff-->
//   [FeedbackController] --fb--> DrivetrainManager --motor_cmd_t (seq k)--> Simulator
//
// Every hop passes the same LCM message types the multi-process graph publishes (no LCM
// instance: the messages are handed over in memory), with the tick's seq/utime carried
// through, so a run here and a lockstep run of config/graphs/sim.yaml compute the same
// thing. Obstacle announcements come from the track as the simulator node makes them.
// Deterministic; no clock, no threads.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/robot_config.h"
#include "drivetrain/drivetrain_manager.h"
#include "feedback/feedback_controller.h"
#include "feedforward/feedforward_controller.h"
#include "occ/feedback_status_t.hpp"
#include "occ/feedforward_status_t.hpp"
#include "occ/motor_cmd_t.hpp"
#include "occ/motor_state_t.hpp"
#include "occ/wheel_speeds_t.hpp"
#include "occ/wheel_state_t.hpp"
#include "planar_control/planar_controller.h"
#include "sim/physics/measures.h"
#include "sim/physics/simulator.h"
#include "sim/physics/track.h"

namespace occ::compose {

// Which stages run, as the demo's modes select them (tools/demo.sh).
struct Stages {
  bool feedforward = false;
  ff::Mode ff_mode = ff::Mode::kExact;
  bool feedback = false;
  feedback::Mode fb_mode = feedback::Mode::kDefault;
};

struct ComposeConfig {
  RobotConfig robot;      // what the controllers are configured with (config/robot.yaml)
  RobotConfig sim_robot;  // the simulated robot; differs from `robot` in robustness runs
  sim::Track track;
  sim::SimOptions sim;
  planar::PlanarConfig planar;
  ff::FeedforwardConfig feedforward;
  feedback::Config feedback;
  drivetrain::DrivetrainConfig drivetrain;
  drivetrain::DrivetrainModel drivetrain_model;
  Stages stages;
  double speed_m_s = 0.010;  // the mission's linear speed command (forward > 0)
  // Added to every announced interior angle (an operator's or detector's error).
  double announced_angle_error_deg = 0.0;
  bool announce_obstacles = true;
};

// The configuration the demo graph uses: config/{robot,planar_control,feedforward,
// feedback,drivetrain}.yaml under `repo_root`, the track file, the track's drive speed,
// 500 Hz, seed 1. Throws ConfigError / ProfileError naming the file.
ComposeConfig LoadComposeConfig(const std::string& repo_root, const std::string& track_file,
                                const Stages& stages);

// Everything the stages exchanged for one tick.
struct TickRecord {
  occ::motor_state_t motor_state{};
  occ::wheel_state_t wheel_state{};
  occ::wheel_speeds_t plan{}, ff{}, fb{};  // ff, fb: stage "" when the stage does not run
  occ::feedforward_status_t ff_status{};
  occ::feedback_status_t fb_status{};
  occ::motor_cmd_t motor_cmd{};
  sim::Truth truth;  // at the tick the cascade answered (before the step)
};

class Composition {
 public:
  // Throws (ConfigError, ProfileError) at construction only.
  explicit Composition(const ComposeConfig& config);
  ~Composition();
  Composition(const Composition&) = delete;
  Composition& operator=(const Composition&) = delete;

  // The cascade answers the simulator's current tick, then the simulator steps once.
  // Equal to Answer() followed by Advance().
  const TickRecord& Step();
  // The stages alone: the cascade answers the simulator's current tick (the record's
  // motor command), without stepping the simulator. Call Advance() before the next
  // Answer(); the benchmark times the stages apart from the physics this way.
  const TickRecord& Answer();
  // Steps the simulator once on the motor command of the last Answer().
  void Advance();
  bool finished() const;
  const sim::Simulator& simulator() const;
  const ComposeConfig& config() const;
  int64_t rejected_announcements() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One run with its §8 measures (sim/physics/measures.h).
struct EdgeResult {
  sim::EdgeFeature feature;
  std::optional<sim::EdgeMeasures> measures;  // empty: the run does not cover the window
};

struct RunResult {
  std::vector<sim::MeasureSample> samples;  // wheel torques as the drivetrain publishes them
  std::vector<EdgeResult> edges;            // per corner edge of the simulated path
  std::array<double, kNumWheels> wheel_travel_rad{};  // wheel side, from the encoders
  double real_distance_m = 0.0;                       // net wheel-centre travel (Table D.1)
  double slip = 0.0;                                  // sim::Slip
  bool finished = false;
  bool stalled = false;  // no forward progress for 5 s
  double sim_s = 0.0;
  std::vector<TickRecord> ticks;  // if keep_ticks
};

// Steps until the track's end, a stall or max_time_s of simulated time.
RunResult Run(Composition* composition, double max_time_s, bool keep_ticks = false);
// Convenience: build the composition from `config` and run it.
RunResult Run(const ComposeConfig& config, double max_time_s, bool keep_ticks = false);

}  // namespace occ::compose
