// Test tool: sends or receives occ::motor_state_t with known contents.
//   occ_lcm_exchange send --seq N [--repeat K] [--interval-us U]   publishes K copies, U apart
//     (20 ms by default; each copy's seq is N + its index with --count-up)
//   occ_lcm_exchange receive --seq N [--timeout-ms T]   exits 0 on the first valid copy
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>
#include <thread>

#include "common/node.h"
#include "occ/motor_state_t.hpp"

namespace {

occ::motor_state_t Expected(int64_t seq) {
  occ::motor_state_t m{};
  m.utime = 1000 * seq;
  m.seq = seq;
  for (int i = 0; i < 4; ++i) {
    m.position_rad[i] = 0.5 * i;
    m.velocity_rad_s[i] = -1.25 * i;
    m.current_a[i] = 0.1 + i;
    m.voltage_v[i] = 12.0 - i;
    m.status[i] = 0x27 + i;
  }
  return m;
}

bool Equal(const occ::motor_state_t& a, const occ::motor_state_t& b) {
  if (a.utime != b.utime || a.seq != b.seq) return false;
  for (int i = 0; i < 4; ++i) {
    if (a.position_rad[i] != b.position_rad[i] || a.velocity_rad_s[i] != b.velocity_rad_s[i] ||
        a.current_a[i] != b.current_a[i] || a.voltage_v[i] != b.voltage_v[i] ||
        a.status[i] != b.status[i]) {
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Sends or receives a known occ::motor_state_t (test tool)"};
  std::string url;
  int64_t seq = 1;
  int repeat = 1;
  int timeout_ms = 2000;
  int interval_us = 20000;
  bool count_up = false;
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL)");
  auto* send = app.add_subcommand("send", "publish the message");
  send->add_option("--seq", seq, "sequence number")->required();
  send->add_option("--repeat", repeat, "number of copies");
  send->add_option("--interval-us", interval_us, "time between copies")->capture_default_str();
  send->add_flag("--count-up", count_up, "copy k carries seq N + k");
  auto* receive = app.add_subcommand("receive", "wait for the message");
  receive->add_option("--seq", seq, "sequence number")->required();
  receive->add_option("--timeout-ms", timeout_ms, "give up after this long");
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);

  lcm::LCM lcm(occ::ResolveLcmUrl(url));
  if (!lcm.good()) {
    std::fprintf(stderr, "cannot open LCM at %s\n", occ::ResolveLcmUrl(url).c_str());
    return 1;
  }
  const occ::motor_state_t expected = Expected(seq);
  if (*send) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < repeat; ++i) {
      occ::motor_state_t m = expected;
      if (count_up) m.seq = seq + i;
      lcm.publish(occ::channel::kMotorState, &m);
      std::this_thread::sleep_until(start +
                                    std::chrono::microseconds(int64_t{interval_us} * (i + 1)));
    }
    return 0;
  }
  bool got = false;
  occ::Subscribe<occ::motor_state_t>(
      lcm, occ::channel::kMotorState, 10,
      [&](const occ::motor_state_t& m) { got = Equal(m, expected); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!got && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(50);
  std::printf(got ? "received motor_state_t seq %ld intact\n" : "no message within timeout\n",
              static_cast<long>(seq));
  return got ? 0 : 1;
}
