// Gamepad through a real kernel input device: creates a virtual pad with /dev/uinput,
// lets teleop's GamepadNode (libevdev) read it, and checks the published commands on
// memq://: stick + deadman -> motion, release -> stop, device removed (hot-unplug) ->
// immediate stop and "unplugged", device back -> reopened, deadman needs a new press;
// button A announces, Start sends the e-stop, and no reconnect ever releases it.
// Needs uinput and evdev (run inside the QEMU VM by gamepad_vm_test.sh); exits 77 if
// /dev/uinput is missing.
#include <fcntl.h>
#include <linux/uinput.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "common/node.h"
#include "occ/estop_t.hpp"
#include "occ/obstacle_t.hpp"
#include "occ/teleop_t.hpp"
#include "teleop/teleop_node.h"

namespace {

int failures = 0;

void Check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAIL", what.c_str());
  if (!ok) ++failures;
}

// A virtual Xbox-style pad; the kernel removes it when the descriptor closes.
class VirtualPad {
 public:
  VirtualPad() : fd_(open("/dev/uinput", O_WRONLY | O_NONBLOCK | O_CLOEXEC)) {
    if (fd_ < 0) return;
    ioctl(fd_, UI_SET_EVBIT, EV_KEY);
    ioctl(fd_, UI_SET_KEYBIT, BTN_TL);
    ioctl(fd_, UI_SET_KEYBIT, BTN_SOUTH);
    ioctl(fd_, UI_SET_KEYBIT, BTN_START);
    ioctl(fd_, UI_SET_EVBIT, EV_ABS);
    for (int code : {ABS_X, ABS_Y}) {
      uinput_abs_setup abs{};
      abs.code = static_cast<__u16>(code);
      abs.absinfo.minimum = -32768;
      abs.absinfo.maximum = 32767;
      ioctl(fd_, UI_ABS_SETUP, &abs);
    }
    uinput_setup setup{};
    setup.id.bustype = BUS_VIRTUAL;
    setup.id.vendor = 0x045e;
    setup.id.product = 0x028e;
    std::snprintf(setup.name, UINPUT_MAX_NAME_SIZE, "occ virtual pad");
    ioctl(fd_, UI_DEV_SETUP, &setup);
    ioctl(fd_, UI_DEV_CREATE);
    char sysname[64] = {};
    if (ioctl(fd_, UI_GET_SYSNAME(sizeof sysname), sysname) >= 0) {
      // sysname is "inputN"; its event node is the only eventM under it.
      const std::string dir = std::string("/sys/devices/virtual/input/") + sysname;
      for (int m = 0; m < 64 && node_.empty(); ++m) {
        const std::string ev = dir + "/event" + std::to_string(m);
        if (access(ev.c_str(), F_OK) == 0) node_ = "/dev/input/event" + std::to_string(m);
      }
    }
    usleep(100000);  // let devtmpfs create the node
  }
  ~VirtualPad() {
    if (fd_ >= 0) {
      ioctl(fd_, UI_DEV_DESTROY);
      close(fd_);
    }
  }
  bool ok() const { return fd_ >= 0 && !node_.empty(); }
  const std::string& node() const { return node_; }
  void Emit(int type, int code, int value) {
    input_event ev{};
    ev.type = static_cast<__u16>(type);
    ev.code = static_cast<__u16>(code);
    ev.value = value;
    if (write(fd_, &ev, sizeof ev) != static_cast<ssize_t>(sizeof ev)) std::perror("write");
  }
  void Sync() { Emit(EV_SYN, SYN_REPORT, 0); }

 private:
  int fd_;
  std::string node_;
};

struct Harness {
  lcm::LCM lcm{"memq://"};
  std::vector<occ::teleop_t> got;
  std::vector<occ::obstacle_t> obstacles;
  std::vector<occ::estop_t> estops;
  Harness() {
    occ::Subscribe<occ::teleop_t>(lcm, occ::channel::kTeleop, 1000,
                                  [this](const occ::teleop_t& m) { got.push_back(m); });
    occ::Subscribe<occ::obstacle_t>(lcm, occ::channel::kObstacle, 100,
                                    [this](const occ::obstacle_t& m) { obstacles.push_back(m); });
    occ::Subscribe<occ::estop_t>(lcm, occ::channel::kEstop, 100,
                                 [this](const occ::estop_t& m) { estops.push_back(m); });
  }
  // Reads the device for `ms`, then one timer tick; returns the last published command.
  occ::teleop_t Run(occ::teleop::GamepadNode& node, int ms, int64_t now_us) {
    pollfd p{node.fd(), POLLIN, 0};
    if (p.fd >= 0 && poll(&p, 1, ms) > 0) node.OnReadable();
    node.OnTimer(now_us);
    while (lcm.handleTimeout(0) > 0) {
    }
    return got.empty() ? occ::teleop_t{} : got.back();
  }
};

}  // namespace

int main() {
  if (access("/dev/uinput", W_OK) != 0) {
    std::printf("SKIP: no /dev/uinput\n");
    return 77;
  }
  auto pad = std::make_unique<VirtualPad>();
  Check(pad->ok(), "virtual pad created at " + pad->node());
  if (!pad->ok()) return 1;

  occ::teleop::GamepadConfig config;
  config.device = pad->node();
  config.mapping.linear = {ABS_Y, -0.04, 0.1};
  config.mapping.angular = {ABS_X, -0.5, 0.1};
  config.mapping.deadman_button = BTN_TL;
  config.mapping.buttons = {{BTN_SOUTH, occ::teleop::Action::kConcave90},
                            {BTN_START, occ::teleop::Action::kEstop}};
  config.reconnect_period_s = 0.1;
  // --list-devices and name: resolution see the pad (its name, usable with the mapping).
  bool listed = false;
  for (const auto& d : occ::teleop::ListInputDevices(config.mapping)) {
    listed = listed || (d.node == pad->node() && d.name == "occ virtual pad" && d.problem.empty());
  }
  Check(listed, "--list-devices shows the pad as usable");
  std::string error;
  Check(occ::teleop::ResolveDevice("name:virtual pad", config.mapping, &error) == pad->node(),
        "name:virtual pad resolves to " + pad->node());
  const std::string unknown =
      occ::teleop::ResolveDevice("name:no such pad", config.mapping, &error);
  Check(unknown.empty() && error.find("'occ virtual pad'") != std::string::npos,
        "an unknown name is refused, naming the devices seen: " + error);
  Harness h;
  occ::teleop::GamepadNode node(h.lcm, config);
  int64_t now = 0;
  occ::teleop_t t = h.Run(node, 0, now);
  Check(node.counters().state == "running", "device opened (state " + node.counters().state + ")");
  Check(!t.deadman && t.linear_speed_m_s == 0.0, "at rest before any input");

  pad->Emit(EV_KEY, BTN_TL, 1);
  pad->Emit(EV_ABS, ABS_Y, -32768);
  pad->Emit(EV_ABS, ABS_X, -32768);
  pad->Sync();
  t = h.Run(node, 500, now += 50000);
  Check(t.deadman && t.linear_speed_m_s == 0.04 && t.angular_speed_rad_s == 0.5,
        "deadman + stick forward-left -> v 0.04 m/s, omega 0.5 rad/s (got " +
            std::to_string(t.linear_speed_m_s) + ", " + std::to_string(t.angular_speed_rad_s) +
            ")");

  pad->Emit(EV_KEY, BTN_SOUTH, 1);
  pad->Sync();
  pad->Emit(EV_KEY, BTN_SOUTH, 0);
  pad->Sync();
  t = h.Run(node, 500, now += 50000);
  Check(h.obstacles.size() == 1 && h.obstacles[0].kind == "concave" &&
            h.obstacles[0].gamma_deg == 90.0 && h.obstacles[0].source == "operator",
        "button A -> one operator announcement, concave 90 deg");
  pad->Emit(EV_KEY, BTN_START, 1);
  pad->Sync();
  pad->Emit(EV_KEY, BTN_START, 0);
  pad->Sync();
  t = h.Run(node, 500, now += 50000);
  Check(h.estops.size() == 1 && h.estops[0].engaged && h.estops[0].source == "gamepad",
        "Start -> the gamepad's e-stop");

  pad->Emit(EV_KEY, BTN_TL, 0);
  pad->Sync();
  t = h.Run(node, 500, now += 50000);
  Check(!t.deadman, "deadman released -> stop");

  pad->Emit(EV_KEY, BTN_TL, 1);
  pad->Sync();
  t = h.Run(node, 500, now += 50000);
  Check(t.deadman, "deadman pressed again -> moving");

  const size_t before = h.got.size();
  pad.reset();  // hot-unplug
  t = h.Run(node, 500, now += 50000);
  Check(node.counters().state == "unplugged",
        "unplug noticed (state " + node.counters().state + ")");
  bool all_stop = h.got.size() > before;
  for (size_t i = before; i < h.got.size(); ++i) all_stop = all_stop && !h.got[i].deadman;
  Check(all_stop, "every command after the unplug is a stop");

  pad = std::make_unique<VirtualPad>();
  // The node reopens config.device; the kernel may number the new pad differently.
  Check(pad->node() == config.device, "re-created pad has the same node " + pad->node());
  for (int i = 0; i < 5; ++i) t = h.Run(node, 50, now += 100000);
  Check(node.counters().state == "running", "reopened after re-plug");
  pad->Emit(EV_ABS, ABS_Y, -32768);
  pad->Sync();
  t = h.Run(node, 500, now += 50000);
  Check(!t.deadman, "after re-plug the stick alone does not drive");
  pad->Emit(EV_KEY, BTN_TL, 1);
  pad->Sync();
  t = h.Run(node, 500, now += 50000);
  Check(t.deadman && t.linear_speed_m_s == 0.04, "fresh deadman press after re-plug drives");
  Check(h.estops.size() == 1, "unplug and re-plug sent no e-stop release (" +
                                  std::to_string(h.estops.size()) + " e-stop messages)");
  std::printf("%s (%d failures)\n", failures == 0 ? "PASS" : "FAIL", failures);
  return failures == 0 ? 0 : 1;
}
