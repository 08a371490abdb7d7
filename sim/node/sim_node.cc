#include "sim/node/sim_node.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <thread>

#include "common/motor_status.h"

namespace occ::sim {

SimNode::SimNode(lcm::LCM* lcm, Simulator* sim, const SimNodeOptions& options)
    : lcm_(lcm), sim_(sim), options_(options), announcer_(*sim, "track:" + options.track_name) {
  Subscribe<occ::motor_cmd_t>(*lcm_, channel::kMotorCmd, kControlQueue,
                              [this](const occ::motor_cmd_t& m) { OnCommand(m); });
  Subscribe<occ::estop_t>(*lcm_, channel::kEstop, 16,
                          [this](const occ::estop_t& m) { OnEstop(m); });
  counters_.ready = true;
  counters_.state = options.mode == Mode::kLockstep ? "lockstep" : "realtime";
}

void SimNode::OnCommand(const occ::motor_cmd_t& msg) {
  ++counters_.received;
  const MotorCommand c = FromLcm(msg);
  if (c.seq > sim_->sensors().seq) {
    // It answers a tick not published yet: forged, or from a run before this simulator
    // started. Taken, its seq would satisfy every lockstep wait to come, and the simulator
    // would run on without reading another command.
    Refuse(c, "answers tick " + std::to_string(c.seq) + ", newer than the newest tick " +
                  std::to_string(sim_->sensors().seq));
    return;
  }
  if (c.seq < command_.seq) {
    ++counters_.stale;  // a late answer: the newer one stands
    return;
  }
  for (double v : c.velocity_rad_s) {
    if (!std::isfinite(v)) {
      // Rejected here and counted; the drives keep their previous targets (docs/STYLE.md 6).
      Refuse(c, "a non-finite speed");
      command_.seq = c.seq;  // it answers the tick, the targets stay
      return;
    }
  }
  command_ = c;
}

void SimNode::OnEstop(const occ::estop_t& m) {
  ApplyEstop(estop_, m.source, m.engaged, m.reason, "sim");
  const std::string mode = options_.mode == Mode::kLockstep ? "lockstep" : "realtime";
  counters_.state = estop_.engaged() ? "E-STOP by " + estop_.holders() : mode;
}

void SimNode::Refuse(const MotorCommand& c, const std::string& why) {
  ++counters_.rejected;
  int64_t suppressed = 0;
  if (log_throttle_.Allow(&suppressed)) {
    spdlog::warn("sim: motor command seq {} rejected: {} ({} more)", c.seq, why, suppressed);
  }
}

void SimNode::PublishTick() {
  const SensorReadings& r = sim_->sensors();
  const Truth truth = sim_->truth();
  // The tick's announcement goes out before the tick itself: the motor state starts the
  // cascade, and feedforward must hold the announcement when that tick's plan reaches it
  // (one hop against three), or a stall here would apply it a tick late.
  if (options_.announce_obstacles) {
    for (const occ::obstacle_t& m : announcer_.Due(truth, r.utime_us, r.seq)) {
      lcm_->publish(channel::kObstacle, &m);
    }
  }
  occ::motor_state_t state = ToLcm(r);
  if (command_stale_) {
    for (int32_t& bits : state.status) bits |= motor_status::kCommandStale;
  }
  if (estop_.engaged()) {
    for (int32_t& bits : state.status) {
      bits = (bits & ~motor_status::kOperationEnabled) | motor_status::kEstop;
    }
  }
  lcm_->publish(channel::kMotorState, &state);
  const occ::sim_truth_t t = ToLcm(truth, sim_->energy(), r.utime_us, r.seq);
  lcm_->publish(channel::kSimTruth, &t);
  counters_.last_seq = r.seq;
}

void SimNode::PublishHealth(bool force) {
  const int64_t now = MonotonicUs();
  if (!force && now < next_health_us_) return;
  next_health_us_ = now + 100000;
  const occ::health_t h = ToLcm("sim", counters_, WallUs());
  lcm_->publish(channel::kHealth, &h);
}

bool SimNode::Done() const {
  if (options_.duration_s > 0) return sim_->time_s() >= options_.duration_s - 1e-9;
  return sim_->finished();
}

// Lockstep: handles messages until the command answering `seq` arrives.
bool SimNode::WaitForCommand(int64_t seq, const std::atomic<bool>& stop) {
  const int64_t deadline = MonotonicUs() + options_.lockstep_timeout.count() * 1000;
  while (command_.seq < seq && !stop.load()) {
    const int64_t left_ms = (deadline - MonotonicUs()) / 1000;
    if (left_ms <= 0) return false;
    lcm_->handleTimeout(static_cast<int>(std::min<int64_t>(left_ms, 100)));
    PublishHealth(false);
  }
  return command_.seq >= seq;
}

int SimNode::Run(const std::atomic<bool>& stop) {
  PublishTick();
  PublishHealth(true);
  const int64_t tick_us = static_cast<int64_t>(std::llround(sim_->tick_s() * 1e6));
  int64_t next_tick_us = MonotonicUs();
  while (!stop.load() && !Done()) {
    const int64_t seq = sim_->sensors().seq;
    if (options_.mode == Mode::kLockstep) {
      if (!WaitForCommand(seq, stop)) {
        if (stop.load()) break;
        ++timeouts_;
        ++counters_.stale;
        int64_t suppressed = 0;
        if (log_throttle_.Allow(&suppressed)) {
          spdlog::warn(
              "sim: no motor command for tick {} within {} ms: keeping the last one ({} more)", seq,
              options_.lockstep_timeout.count(), suppressed);
        }
      }
    } else {
      next_tick_us += tick_us;
      while (!stop.load()) {
        const int64_t left_us = next_tick_us - MonotonicUs();
        if (left_us <= 0) break;
        lcm_->handleTimeout(static_cast<int>(std::max<int64_t>(1, left_us / 1000)));
        PublishHealth(false);
      }
    }
    const int64_t t0 = MonotonicUs();
    // Under an e-stop the drives hold zero speed, as the bridge's Quick Stop makes them; in
    // realtime a stale command is a target of zero, as the bridge's watchdog makes it.
    const int64_t watchdog_ticks = std::llround(options_.watchdog_s / sim_->tick_s());
    command_stale_ = options_.mode == Mode::kRealtime && seq - command_.seq > watchdog_ticks;
    const std::array<double, kNumWheels> zero{};
    const bool hold = estop_.engaged() || command_stale_;
    sim_->Step(hold ? zero : command_.velocity_rad_s, command_.enable || estop_.engaged());
    counters_.RecordStep(double(MonotonicUs() - t0));
    PublishTick();
    PublishHealth(false);
  }
  counters_.state = "finished";
  PublishHealth(true);
  return 0;
}

}  // namespace occ::sim
