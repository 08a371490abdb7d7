// occ_estop (./occ estop [--release]): the operator's emergency stop from a terminal.
//
//   estop_t on OCC_ESTOP --> occ_motor_bridge: quick stop to every drive, latched
//   OCC_MOTOR_STATE <-- motor_status::kEstop on all four drives: confirmed, with the tick
//
// A release only lifts the e-stop this source engaged (--source, "cli" by default); the
// bridge refuses another's. Exit 0 once the bridge's ticks show the change, 1 if they do not
// within --wait-s (no bridge on this LCM URL, or the e-stop is still held by another source),
// 100-127 on bad flags (CLI11).
#include <poll.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <lcm/lcm-cpp.hpp>

#include "common/motor_status.h"
#include "common/node.h"
#include "occ/estop_t.hpp"
#include "occ/motor_state_t.hpp"

namespace {

// True if every drive of the tick carries kEstop (`engaged`) or none does (release).
bool Shows(const occ::motor_state_t& s, bool engaged) {
  for (int32_t bits : s.status) {
    if (((bits & occ::motor_status::kEstop) != 0) != engaged) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  bool release = false;
  std::string source = "cli", reason = "operator", lcm_url;
  double wait_s = 1.0;
  CLI::App app{"occ_estop: engage (or --release) the operator's e-stop of the motor bridge"};
  app.add_flag("--release", release, "release the e-stop this source engaged");
  app.add_option("--source", source, "who acts (a release must come from the same source)")
      ->capture_default_str();
  app.add_option("--reason", reason, "free text for the record")->capture_default_str();
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_option("--wait-s", wait_s, "wait this long for the bridge's ticks to show it")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  lcm::LCM lcm(occ::ResolveLcmUrl(lcm_url));
  if (!lcm.good()) {
    spdlog::error("LCM initialisation failed ({})", occ::ResolveLcmUrl(lcm_url));
    return 1;
  }
  int64_t confirmed_seq = -1, first_seq = -1;
  occ::Subscribe<occ::motor_state_t>(lcm, occ::channel::kMotorState, 1000,
                                     [&](const occ::motor_state_t& s) {
                                       if (first_seq < 0) first_seq = s.seq;
                                       if (confirmed_seq < 0 && Shows(s, !release)) {
                                         confirmed_seq = s.seq;
                                       }
                                     });
  occ::estop_t m{};
  m.utime = occ::WallUs();
  m.seq = 0;
  m.source = source;
  m.engaged = !release;
  m.reason = reason;
  const int64_t t0 = occ::MonotonicUs();
  lcm.publish(occ::channel::kEstop, &m);
  spdlog::warn("e-stop {} sent by '{}'", release ? "release" : "ENGAGE", source);
  const int64_t deadline = t0 + static_cast<int64_t>(wait_s * 1e6);
  while (confirmed_seq < 0 && occ::MonotonicUs() < deadline) {
    pollfd fd{lcm.getFileno(), POLLIN, 0};
    const int64_t left_ms = std::max<int64_t>((deadline - occ::MonotonicUs()) / 1000, 1);
    if (::poll(&fd, 1, static_cast<int>(left_ms)) > 0) lcm.handle();
  }
  if (confirmed_seq >= 0) {
    // Ticks after the first one received since sending: 0 or 1 is "within one tick" (the
    // first may have been in flight before the bridge read the e-stop).
    spdlog::info("the bridge shows it from tick {} (+{} ticks, {:.1f} ms after sending)",
                 confirmed_seq, confirmed_seq - first_seq, (occ::MonotonicUs() - t0) / 1000.0);
    return 0;
  }
  if (first_seq < 0) {
    spdlog::error("no motor bridge ticks within {} s on {}", wait_s, occ::ResolveLcmUrl(lcm_url));
  } else {
    spdlog::error("the bridge's ticks do not show the {} within {} s{}",
                  release ? "release" : "e-stop", wait_s,
                  release ? " (held by another source?)" : "");
  }
  return 1;
}
