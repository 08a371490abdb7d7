#include "teleop/teleop_node.h"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "common/tick_clock.h"
#include "occ/wheel_state_t.hpp"
#include "teleop/teleop_lcm.h"

namespace occ::teleop {
namespace {

// Publishes an action's messages and logs it; returns its text.
std::string PublishAction(lcm::LCM& lcm, const ActionMessages& m) {
  if (m.obstacle) lcm.publish(channel::kObstacle, &*m.obstacle);
  if (m.estop) lcm.publish(channel::kEstop, &*m.estop);
  if (m.estop && m.estop->engaged) {
    spdlog::warn("teleop: {}", m.text);
  } else {
    spdlog::info("teleop: {}", m.text);
  }
  return m.text;
}

}  // namespace

MissionNode::MissionNode(lcm::LCM& lcm, const Mission& mission)
    : lcm_(lcm), runner_(mission), source_("mission:" + mission.file) {
  // Ready once the mission is loaded: with --clock ticks it waits for the first tick.
  counters_.ready = true;
  counters_.state = "waiting for clock";
}

void MissionNode::SubscribeTicks() {
  Subscribe<occ::wheel_state_t>(lcm_, channel::kWheelState, kControlQueue,
                                [this](const occ::wheel_state_t& m) { OnTick(m.utime, m.seq); });
}

void MissionNode::OnTick(int64_t utime, int64_t seq) {
  if (tick_clock_us_ < 0) {
    tick_clock_us_ = utime;
  } else if (InFarFuture(utime, last_tick_utime_)) {
    ++counters_.rejected;
    tick_clock_us_ += kMaxFutureUs;
  } else if (utime > last_tick_utime_) {
    tick_clock_us_ += utime - last_tick_utime_;
  }
  last_tick_utime_ = utime;
  Step(tick_clock_us_, utime, seq);
}

void MissionNode::Step(int64_t clock_us, int64_t utime, int64_t tick_seq) {
  ++counters_.received;
  if (done_) return;
  const MissionStep step = runner_.Advance(clock_us);
  for (const ObstacleAnnouncement& o : step.obstacles) {
    occ::obstacle_t msg = ToLcm(o, utime, obstacle_seq_++);
    msg.tick_seq = tick_seq;
    lcm_.publish(channel::kObstacle, &msg);
    spdlog::info("teleop: t={:.3f} s: announced {} edge (gamma {} deg) in {} m", step.t_s, o.kind,
                 o.gamma_deg, o.distance_m);
  }
  const MissionSample& s = step.sample;
  occ::teleop_t msg = MakeTeleop(utime, seq_++, source_, s.linear_speed_m_s, s.angular_speed_rad_s,
                                 s.deadman && !s.finished);
  msg.tick_seq = tick_seq;
  lcm_.publish(channel::kTeleop, &msg);
  if (s.segment != last_segment_) {
    if (s.finished) {
      spdlog::info("teleop: t={:.3f} s: mission finished, stopping", step.t_s);
    } else {
      spdlog::info("teleop: t={:.3f} s: segment {}: v={} m/s omega={} rad/s{}", step.t_s, s.segment,
                   s.linear_speed_m_s, s.angular_speed_rad_s,
                   s.deadman ? "" : " (deadman released)");
    }
    last_segment_ = s.segment;
  }
  counters_.ready = true;
  counters_.state = s.finished ? "finished" : "segment " + std::to_string(s.segment);
  done_ = step.done;
}

GamepadNode::GamepadNode(lcm::LCM& lcm, const GamepadConfig& config, const AnnounceConfig& announce)
    : lcm_(lcm), config_(config), mapper_(config.mapping), actions_("gamepad", announce) {
  // Ready from the start: without a device it works by sending stops (state says why).
  counters_.ready = true;
  counters_.state = "no device";
}

void GamepadNode::TryOpen(int64_t now_us) {
  next_open_us_ = now_us + static_cast<int64_t>(1e6 * config_.reconnect_period_s);
  std::string error;
  device_ = GamepadDevice::Open(config_.device, config_.mapping, &mapper_, &error);
  if (!device_) {
    if (!reported_missing_) {
      spdlog::error("teleop: gamepad not available: {}; sending stop, retrying every {} s", error,
                    config_.reconnect_period_s);
    }
    reported_missing_ = true;
    counters_.state = unplugged_ ? "unplugged" : "no device";
    return;
  }
  spdlog::info("teleop: gamepad '{}' on {}: hold the deadman button to drive", device_->name(),
               config_.device);
  if (!device_->missing_buttons().empty()) {
    spdlog::warn("teleop: gamepad '{}' has no button for {}: use ./occ estop or the keyboard",
                 device_->name(), device_->missing_buttons());
  }
  reported_missing_ = false;
  unplugged_ = false;
  counters_.state = "running";
}

void GamepadNode::OnReadable() {
  if (!device_) return;
  ++counters_.received;
  const bool alive = device_->Drain(&mapper_);
  for (Action a : mapper_.TakeActions()) {
    PublishAction(lcm_, actions_.On(a, WallUs(), mapper_.command().linear_speed_m_s));
    counters_.state = actions_.estop_sent() ? "E-STOP sent" : "running";
  }
  if (alive) return;
  spdlog::error(
      "teleop: gamepad {} unplugged: STOP sent (deadman released); plug it back in "
      "and press the deadman button again to drive",
      config_.device);
  device_.reset();
  mapper_.Reset();
  reported_missing_ = true;
  unplugged_ = true;
  counters_.state = "unplugged";
  PublishStop();
}

void GamepadNode::OnTimer(int64_t now_us) {
  if (!device_ && now_us >= next_open_us_) TryOpen(now_us);
  Publish(device_ ? mapper_.command() : PadCommand{});
}

void GamepadNode::PublishStop() { Publish(PadCommand{}); }

void GamepadNode::Publish(const PadCommand& c) {
  const occ::teleop_t msg =
      MakeTeleop(WallUs(), seq_++, "gamepad", c.linear_speed_m_s, c.angular_speed_rad_s, c.deadman);
  lcm_.publish(channel::kTeleop, &msg);
}

KeyboardNode::KeyboardNode(lcm::LCM& lcm, const KeyboardConfig& config,
                           const AnnounceConfig& announce)
    : lcm_(lcm), mapper_(config), actions_("keyboard", announce) {
  counters_.ready = true;
  counters_.state = "disarmed";
}

void KeyboardNode::OnBytes(const std::string& bytes) {
  for (char key : TranslateKeys(bytes)) {
    ++counters_.received;
    if (const std::optional<Action> a = KeyAction(key)) {
      if (*a == Action::kEstop) mapper_.OnKey(' ');  // stop and disarm too
      const std::string text =
          PublishAction(lcm_, actions_.On(*a, WallUs(), mapper_.command().linear_speed_m_s));
      std::fprintf(stderr, "\r%-60s\r\n", text.c_str());
      if (*a == Action::kEstop) Publish(mapper_.command());
      counters_.state = actions_.estop_sent() ? "E-STOP sent" : "disarmed";
      continue;
    }
    const KeyResult r = mapper_.OnKey(key);
    if (r == KeyResult::kQuit) quit_ = true;
    if (r == KeyResult::kIgnored) continue;
    const KeyCommand c = mapper_.command();
    std::fprintf(stderr, "\rv %+.3f m/s  omega %+.2f rad/s  %s%s   ", c.linear_speed_m_s,
                 c.angular_speed_rad_s, c.deadman ? "ARMED" : "stopped",
                 actions_.estop_sent() ? "  E-STOP sent (R releases)" : "");
    counters_.state = c.deadman ? "armed" : "disarmed";
    Publish(c);
  }
}

void KeyboardNode::OnTimer() { Publish(mapper_.command()); }

void KeyboardNode::PublishStop() { Publish(KeyCommand{}); }

void KeyboardNode::Publish(const KeyCommand& c) {
  const occ::teleop_t msg = MakeTeleop(WallUs(), seq_++, "keyboard", c.linear_speed_m_s,
                                       c.angular_speed_rad_s, c.deadman);
  lcm_.publish(channel::kTeleop, &msg);
}

int RunLoop(lcm::LCM& lcm, const HealthCounters& counters, const LoopOptions& options) {
  std::atomic<bool>& stop = InstallStopSignals();
  constexpr int64_t kHealthPeriodUs = 100000;
  int64_t next_health_us = MonotonicUs();
  int64_t next_timer_us = next_health_us;
  while (!stop.load()) {
    if (options.keep_going && !options.keep_going()) break;
    int64_t now = MonotonicUs();
    if (now >= next_timer_us) {
      if (options.on_timer) options.on_timer(now);
      next_timer_us = now + options.period_us;
    }
    if (now >= next_health_us) {
      const occ::health_t h = occ::ToLcm(options.node_name, counters, WallUs());
      lcm.publish(channel::kHealth, &h);
      next_health_us = now + kHealthPeriodUs;
    }
    now = MonotonicUs();
    const int64_t wait_us = std::max<int64_t>(0, std::min(next_timer_us, next_health_us) - now);
    pollfd fds[2] = {{lcm.getFileno(), POLLIN, 0}, {-1, POLLIN, 0}};
    if (options.extra_fd) fds[1].fd = options.extra_fd();
    const int n = poll(fds, fds[1].fd >= 0 ? 2 : 1, static_cast<int>(wait_us / 1000));
    if (n <= 0) continue;
    if (fds[0].revents & POLLIN) {
      if (lcm.handleTimeout(0) < 0) return 1;
    }
    if (fds[1].fd >= 0 && fds[1].revents != 0 && options.on_readable) options.on_readable();
  }
  return 0;
}

}  // namespace occ::teleop
