// occ_announce (./occ announce): an operator's obstacle announcement, as on the thesis'
// robot, where the operator started the feedforward by announcing each edge by eye.
//
//   flags --> the feedforward's own check (FeedforwardController) --> OCC_OBSTACLE
//         <-- OCC_FF_STATUS: the crossing is active / "corrected" / "cancelled"
//
// It refuses an announcement the feedforward would refuse, with its reason (exit 2), so an
// operator learns at once that "concave 200" is not an edge. Published with source
// "operator" and tick_seq -1 (tied to no tick: the feedforward takes it at its next plan),
// and with its own seq (--seq, default the wall-clock time in microseconds, so that no two
// invocations share one), printed for a later --corrects SEQ or --cancel SEQ. A correction
// is checked on its own numbers only and a cancel not at all: only the feedforward knows
// the active crossing, and refuses one that names none (its log says why).
#include <poll.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "common/config.h"
#include "common/node.h"
#include "common/robot_config.h"
#include "common/share.h"
#include "feedforward/feedforward_config.h"
#include "feedforward/feedforward_controller.h"
#include "occ/feedforward_status_t.hpp"
#include "occ/obstacle_t.hpp"

namespace {

struct Flags {
  std::string kind;
  double gamma_deg = 0.0;
  double size_m = 0.0;
  std::string spec;
  double distance_m = 0.05;
  int direction = 1;
  std::string source = "operator";
  std::string robot = occ::ResolveShared("config/robot.yaml");
  std::string feedforward_config = occ::ResolveShared("config/feedforward.yaml");
  std::string mode;  // the feedforward's --mode, if the graph gives one
  std::string lcm_url;
  double wait_s = 1.0;
  int64_t seq = 0;       // --seq, else the wall-clock time [us]
  int64_t cancel = 0;    // --cancel SEQ: withdraw that announcement
  int64_t corrects = 0;  // --corrects SEQ: these numbers replace that announcement's
  bool cancels = false, corrects_one = false;
};

occ::ff::Obstacle ObstacleOf(const Flags& f) {
  occ::ff::Obstacle o;
  o.source = f.source;
  o.kind = f.cancels ? "cancel" : f.kind;
  o.seq = f.seq;
  o.revises = f.cancels || f.corrects_one;
  o.revises_seq = f.cancels ? f.cancel : f.corrects;
  o.gamma_deg = f.gamma_deg;
  o.size_m = f.size_m;
  o.spec = f.spec;
  o.distance_m = f.distance_m;
  o.direction = f.direction;
  return o;
}

occ::obstacle_t ToMessage(const occ::ff::Obstacle& o) {
  occ::obstacle_t m{};
  m.utime = occ::WallUs();
  m.seq = o.seq;
  m.tick_seq = -1;
  m.source = o.source;
  m.kind = o.kind;
  m.gamma_deg = o.gamma_deg;
  m.size_m = o.size_m;
  m.spec = o.spec;
  m.distance_m = o.distance_m;
  m.direction = static_cast<int8_t>(o.direction);
  m.revises = o.revises;
  m.revises_seq = o.revises_seq;
  return m;
}

bool IsCancel(const occ::ff::Obstacle& o) { return o.revises && o.kind == "cancel"; }

// Feedforward statuses that show an announcement taken: the crossing active, or the phase
// "corrected" / "cancelled" of its first tick. Subscribed before the announcement is
// published, so that a status of one tick is not missed.
class TakenWatch {
 public:
  TakenWatch(lcm::LCM& lcm, const occ::obstacle_t& msg)
      : lcm_(lcm),
        phase_(!msg.revises           ? ""
               : msg.kind == "cancel" ? "cancelled"
                                      : "corrected") {
    sub_ = occ::Subscribe<occ::feedforward_status_t>(
        lcm_, occ::channel::kFfStatus, 100, [this](const occ::feedforward_status_t& s) {
          taken_ = taken_ || (phase_.empty() ? s.active : s.phase == phase_);
        });
  }
  ~TakenWatch() { lcm_.unsubscribe(sub_); }
  TakenWatch(const TakenWatch&) = delete;
  TakenWatch& operator=(const TakenWatch&) = delete;

  // Waits up to `wait_s`; true if a status showed it taken.
  bool Wait(double wait_s) {
    const int64_t deadline = occ::MonotonicUs() + static_cast<int64_t>(wait_s * 1e6);
    while (!taken_ && occ::MonotonicUs() < deadline) {
      pollfd fd{lcm_.getFileno(), POLLIN, 0};
      const int64_t left_ms = (deadline - occ::MonotonicUs()) / 1000;
      if (::poll(&fd, 1, static_cast<int>(std::max<int64_t>(left_ms, 1))) > 0) lcm_.handle();
    }
    return taken_;
  }

 private:
  lcm::LCM& lcm_;
  std::string phase_;  // "": the crossing active
  bool taken_ = false;
  lcm::Subscription* sub_ = nullptr;
};

void AddFlags(CLI::App& app, Flags& f) {
  CLI::Option* kind = app.add_option("--kind", f.kind, "concave | convex | iprofile | step | spec")
                          ->check(CLI::IsMember({"concave", "convex", "iprofile", "step", "spec"}));
  CLI::Option* numbers[] = {
      kind,
      app.add_option("--gamma-deg", f.gamma_deg,
                     "interior angle: [90, 180) concave, (180, 270] convex"),
      app.add_option("--size-m", f.size_m, "I-profile thickness or step height [m]"),
      app.add_option("--spec", f.spec, "profile SPEC (kinematics syntax) for --kind spec"),
      app.add_option("--distance-m", f.distance_m,
                     "leading wheel travel from now until the edge begins (what the operator sees)")
          ->capture_default_str(),
      app.add_option("--corrects", f.corrects,
                     "correct the active announcement of this --source with this seq (the "
                     "original or a correction): the numbers given replace it, counted from now")};
  CLI::Option* cancel =
      app.add_option("--cancel", f.cancel,
                     "withdraw the active announcement of this --source with this seq (the "
                     "original or a correction); the set-points return to the plan");
  for (CLI::Option* o : numbers) cancel->excludes(o);
  app.add_option("--seq", f.seq, "this announcement's seq (default: wall-clock microseconds)");
  app.add_option("--direction", f.direction, "+1 driving forward, -1 backward")
      ->capture_default_str()
      ->check(CLI::IsMember({-1, 1}));
  app.add_option("--source", f.source, "who announces")->capture_default_str();
  app.add_option("--robot", f.robot, "robot file")->capture_default_str();
  app.add_option("--feedforward-config", f.feedforward_config,
                 "the feedforward's config, whose rules the announcement must pass")
      ->capture_default_str();
  app.add_option("--mode", f.mode, "the feedforward's mode, if its graph overrides the config's")
      ->check(CLI::IsMember({"exact", "thesis-time", "thesis-travel"}));
  app.add_option("--lcm-url", f.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_option("--wait-s", f.wait_s,
                 "wait this long for the feedforward to report it taken (0: do not wait)")
      ->capture_default_str();
}

// The feedforward's own rules: "" if the announcement passes, else the reason. A cancel
// carries no numbers to check; a correction is checked on its own numbers, since this
// process has no crossing to correct. Throws ConfigError.
std::string LocalCheck(const Flags& f, const occ::ff::Obstacle& o) {
  if (IsCancel(o)) return "";
  occ::ff::FeedforwardConfig config =
      occ::ff::LoadConfig(f.feedforward_config, occ::LoadRobotConfig(f.robot));
  if (!f.mode.empty()) config.mode = *occ::ff::ParseMode(f.mode);
  occ::ff::FeedforwardController check(config);
  return o.revises ? check.Check(o) : check.Announce(o);
}

void LogSent(const occ::obstacle_t& m) {
  if (m.revises && m.kind == "cancel") {
    spdlog::info("cancel of '{}' seq {} sent (seq {})", m.source, m.revises_seq, m.seq);
    return;
  }
  spdlog::info(
      "{} {} gamma {} deg, size {} m, {} m ahead, direction {:+d}: seq {} (--corrects {} "
      "or --cancel {} to revise it)",
      m.revises ? "correction of seq " + std::to_string(m.revises_seq) + ":" : "announced", m.kind,
      m.gamma_deg, m.size_m, m.distance_m, m.direction, m.seq, m.seq, m.seq);
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  CLI::App app{
      "occ_announce: announce, correct or cancel an obstacle for the feedforward (OCC_OBSTACLE, "
      "source operator), checked by the feedforward's own rules first"};
  AddFlags(app, f);
  CLI11_PARSE(app, argc, argv);
  f.cancels = app.count("--cancel") > 0;
  f.corrects_one = app.count("--corrects") > 0;
  if (!f.cancels && f.kind.empty()) return app.exit(CLI::RequiredError("--kind (or --cancel SEQ)"));
  if (app.count("--seq") == 0) f.seq = occ::WallUs();

  const occ::ff::Obstacle obstacle = ObstacleOf(f);
  try {
    const std::string why = LocalCheck(f, obstacle);
    if (!why.empty()) {
      spdlog::error("announcement refused (as the feedforward would): {}", why);
      return 2;
    }
  } catch (const occ::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  lcm::LCM lcm(occ::ResolveLcmUrl(f.lcm_url));
  if (!lcm.good()) {
    spdlog::error("LCM initialisation failed ({})", occ::ResolveLcmUrl(f.lcm_url));
    return 1;
  }
  const occ::obstacle_t msg = ToMessage(obstacle);
  TakenWatch watch(lcm, msg);
  lcm.publish(occ::channel::kObstacle, &msg);
  LogSent(msg);
  if (f.wait_s <= 0.0) return 0;
  const bool taken = watch.Wait(f.wait_s);
  const char* what = !msg.revises           ? "the crossing active"
                     : msg.kind == "cancel" ? "the crossing cancelled"
                                            : "the correction taken";
  if (taken) {
    spdlog::info("the feedforward reports {}", what);
    return 0;
  }
  spdlog::error(
      "no feedforward reported {} within {} s (is the graph running, on {}? the feedforward's log "
      "names the reason of a refusal)",
      what, f.wait_s, occ::ResolveLcmUrl(f.lcm_url));
  return 1;
}
