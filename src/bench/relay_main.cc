// occ_bench_relay: the bare LCM hop the pipeline benchmark compares the stages with.
//   in:  every --map IN=OUT: raw messages on channel IN
//   out: the same bytes, unchanged, on channel OUT (no decoding, no work)
//   Queue capacity 1 per subscription, like the control nodes (common/node.h), so one
//   relay process with two maps stands in for the drivetrain's two hops.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <vector>

#include "common/node.h"

namespace {

struct Relay {
  lcm::LCM* lcm;
  std::string out;
  void On(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    lcm->publish(out, rbuf->data, rbuf->data_size);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OCC benchmark relay: re-publishes raw LCM messages on the next channel"};
  std::string url;
  std::vector<std::string> maps;
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL or loopback udpm)");
  app.add_option("--map", maps, "IN=OUT: re-publish channel IN on channel OUT (repeatable)")
      ->required();
  CLI11_PARSE(app, argc, argv);
  lcm::LCM lcm(occ::ResolveLcmUrl(url));
  if (!lcm.good()) {
    spdlog::error("occ_bench_relay: cannot open LCM at {}", occ::ResolveLcmUrl(url));
    return 1;
  }
  std::vector<std::unique_ptr<Relay>> relays;
  for (const std::string& m : maps) {
    const size_t eq = m.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == m.size()) {
      spdlog::error("occ_bench_relay: --map {}: expected IN=OUT", m);
      return 2;
    }
    relays.push_back(std::make_unique<Relay>(Relay{&lcm, m.substr(eq + 1)}));
    lcm::Subscription* sub = lcm.subscribe(m.substr(0, eq), &Relay::On, relays.back().get());
    sub->setQueueCapacity(occ::kControlQueue);
  }
  occ::HealthCounters health;
  health.ready = true;
  health.state = "running";
  occ::RunOptions options;
  options.node_name = "relay";
  return occ::RunNode(lcm, health, options);
}
