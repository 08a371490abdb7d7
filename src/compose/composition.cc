#include "compose/composition.h"

#include <algorithm>
#include <cmath>

#include "common/config.h"
#include "drivetrain/drivetrain_lcm.h"
#include "feedback/feedback_config.h"
#include "feedback/feedback_lcm.h"
#include "feedforward/feedforward_config.h"
#include "feedforward/feedforward_lcm.h"
#include "occ/obstacle_t.hpp"
#include "occ/teleop_t.hpp"
#include "planar_control/planar_lcm.h"
#include "sim/node/announcer.h"
#include "sim/node/sim_lcm.h"
#include "sim/physics/run.h"

namespace occ::compose {

ComposeConfig LoadComposeConfig(const std::string& repo_root, const std::string& track_file,
                                const Stages& stages) {
  ComposeConfig c;
  const std::string dir = repo_root + "/config/";
  c.robot = LoadRobotConfig(dir + "robot.yaml");
  c.sim_robot = c.robot;
  c.track = sim::LoadTrack(track_file);
  c.planar = planar::LoadPlanarConfig(dir + "planar_control.yaml", c.robot);
  c.feedforward = ff::LoadConfig(dir + "feedforward.yaml", c.robot);
  c.feedforward.mode = stages.ff_mode;
  c.feedback = feedback::LoadConfig(dir + "feedback.yaml", c.robot);
  c.feedback.mode = stages.fb_mode;
  c.drivetrain = drivetrain::LoadDrivetrainConfig(dir + "drivetrain.yaml");
  c.drivetrain_model = drivetrain::ModelFromRobot(c.robot);
  c.stages = stages;
  c.speed_m_s = c.track.drive_speed_m_s;
  return c;
}

struct Composition::Impl {
  explicit Impl(const ComposeConfig& c)
      : config(c),
        sim(c.sim_robot, c.track, c.sim),
        drivetrain(c.drivetrain, c.drivetrain_model),
        planar(c.planar),
        feedforward(c.feedforward),
        feedback(c.feedback),
        announcer(sim, "track:" + sim.track().source_file, c.announced_angle_error_deg) {}

  void Announce(const sim::Truth& truth, int64_t utime, int64_t seq);
  const TickRecord& Answer();
  void Advance();

  ComposeConfig config;
  sim::Simulator sim;
  drivetrain::DrivetrainManager drivetrain;
  planar::PlanarController planar;
  ff::FeedforwardController feedforward;
  feedback::FeedbackController feedback;
  sim::ObstacleAnnouncer announcer;
  int64_t rejected_announcements = 0;
  TickRecord record;
};

// The announcements due at this tick, handed to feedforward as its node takes them.
void Composition::Impl::Announce(const sim::Truth& truth, int64_t utime, int64_t seq) {
  for (const occ::obstacle_t& m : announcer.Due(truth, utime, seq)) {
    if (config.stages.feedforward && !feedforward.Announce(ff::FromLcm(m)).empty()) {
      ++rejected_announcements;
    }
  }
}

const TickRecord& Composition::Impl::Answer() {
  TickRecord& r = record;
  const sim::SensorReadings& readings = sim.sensors();
  r.truth = sim.truth();
  r.motor_state = sim::ToLcm(readings);
  const int64_t seq = r.motor_state.seq, utime = r.motor_state.utime;
  if (config.announce_obstacles) Announce(r.truth, utime, seq);

  // drivetrain node: OCC_MOTOR_STATE -> OCC_WHEEL_STATE (and a hold command if stale)
  const drivetrain::TickResult tick = drivetrain.OnMotorState(drivetrain::FromLcm(r.motor_state));
  r.wheel_state = occ::ToLcm(tick.wheel);

  // teleop (mission on the tick clock) and planar control: a command stamped with this tick
  occ::teleop_t teleop{};
  teleop.utime = utime;
  teleop.tick_seq = seq;
  teleop.linear_speed_m_s = config.speed_m_s;
  teleop.deadman = true;
  teleop.source = "mission";
  planar.SetCommand(planar::FromLcm(teleop), utime);
  r.plan = planar::ToLcm(planar.Step(utime), seq, utime);

  occ::wheel_speeds_t setpoint = r.plan;
  if (config.stages.feedforward) {
    feedforward.OnWheelState(occ::FromLcm(r.wheel_state));
    const ff::Output out = feedforward.Step(occ::FromLcm(r.plan));
    r.ff = occ::ToLcm(out.speeds, "feedforward");
    r.ff_status = ff::ToLcm(out.status, seq, utime);
    setpoint = r.ff;
  }
  if (config.stages.feedback) {
    feedback.OnWheelState(occ::FromLcm(r.wheel_state));
    feedback::Status status;
    const WheelSetpoints in = occ::FromLcm(setpoint);
    r.fb = occ::ToLcm(feedback.Step(in, &status), "feedback");
    r.fb_status = feedback::ToLcm(status, in, config.feedback.mode);
    setpoint = r.fb;
  }

  // drivetrain node: set-point -> OCC_MOTOR_CMD. In lockstep the simulator steps on the
  // first command that answers the tick: a hold command, if the manager issued one.
  const drivetrain::SetpointResult cmd = drivetrain.OnSetpoint(occ::FromLcm(setpoint));
  if (tick.hold_command) {
    r.motor_cmd = occ::ToLcm(*tick.hold_command);
  } else if (cmd.command) {
    r.motor_cmd = occ::ToLcm(*cmd.command);
  }  // else: the simulator times out and keeps the previous command
  return r;
}

void Composition::Impl::Advance() {
  std::array<double, kNumWheels> target{};
  for (int i = 0; i < kNumWheels; ++i) target[i] = record.motor_cmd.velocity_rad_s[i];
  sim.Step(target, record.motor_cmd.enable);
}

Composition::Composition(const ComposeConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Composition::~Composition() = default;
const TickRecord& Composition::Step() {
  impl_->Answer();
  impl_->Advance();
  return impl_->record;
}
const TickRecord& Composition::Answer() { return impl_->Answer(); }
void Composition::Advance() { impl_->Advance(); }
bool Composition::finished() const { return impl_->sim.finished(); }
const sim::Simulator& Composition::simulator() const { return impl_->sim; }
const ComposeConfig& Composition::config() const { return impl_->config; }
int64_t Composition::rejected_announcements() const { return impl_->rejected_announcements; }

RunResult Run(Composition* composition, double max_time_s, bool keep_ticks) {
  RunResult out;
  const sim::Simulator& sim = composition->simulator();
  const RobotConfig& robot = sim.robot();
  sim::LoopResult loop = sim::RunLoop(sim, max_time_s, [&] {
    const TickRecord& tick = composition->Step();
    sim::MeasureSample m;
    m.time_s = tick.motor_state.utime * 1e-6;
    for (int i = 0; i < kNumWheels; ++i) m.wheel_torque_nm[i] = tick.wheel_state.torque_nm[i];
    m.s_lead_m = tick.truth.s_front_m;
    m.s_trail_m = tick.truth.s_rear_m;
    if (keep_ticks) out.ticks.push_back(tick);
    return m;
  });
  out.samples = std::move(loop.samples);
  out.finished = loop.finished;
  out.stalled = loop.stalled;
  out.sim_s = loop.sim_s;
  out.wheel_travel_rad =
      drivetrain::MotorTravelToWheel(loop.motor_travel_rad, drivetrain::ModelFromRobot(robot));
  out.real_distance_m = loop.real_distance_m;
  out.slip = sim::Slip(out.wheel_travel_rad, robot.geometry.wheel_radius_m, out.real_distance_m);
  for (const sim::EdgeSpan& span : sim::CornerEdges(sim.path(), robot.geometry.wheel_distance_m)) {
    EdgeResult e;
    e.feature = {span.begin_s_m, span.end_s_m};
    e.measures = sim::MeasureEdge(out.samples, e.feature);
    out.edges.push_back(e);
  }
  return out;
}

RunResult Run(const ComposeConfig& config, double max_time_s, bool keep_ticks) {
  Composition composition(config);
  return Run(&composition, max_time_s, keep_ticks);
}

}  // namespace occ::compose
