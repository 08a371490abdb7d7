// The cascade stage of the real-SocketCAN test (bridge_in_vm.sh): the real nodes drive the
// real bridge, and occ_can_vm_probe --cascade-mission only observes.
//
//   occ_teleop --clock wall (mission file) --OCC_TELEOP--> occ_planar_control
//     --OCC_WHEEL_PLAN--> occ_drivetrain --OCC_MOTOR_CMD--> occ_motor_bridge --vcan0-->
//     occ_can_emulator (first-order plant) --vcan0--> occ_motor_bridge --OCC_MOTOR_STATE-->
//
// The probe records every OCC_MOTOR_CMD and OCC_MOTOR_STATE, signals when the drives are
// up and the VM holds the cycle (the script then hands occ_teleop its mission), waits for
// the script to say the mission is over and prints one "ASSERT cascade.<name> PASS|FAIL:
// ..." line per check.
#pragma once

#include <string>
#include <vector>

namespace occ::vm_probe {

struct CascadeOptions {
  std::string lcm_url;
  std::string mission;  // the mission occ_teleop plays (its speeds are the expectation)
  std::string robot;    // config/robot.yaml: wheel radius, gear, motor signs
  // "ready" is written to it once the drives are up and the VM holds the cycle (a FIFO
  // the script blocks on).
  std::string ready_file;
  std::string done_file;       // written by the script after the mission: occ_teleop's exit code
  std::string drivetrain_log;  // occ_drivetrain's log ("HOLD at tick N" lines)
  double rate_hz = 500.0;      // the bridge's CAN cycle
  double time_limit_s = 0.0;   // > 0: skip (77) once this much time has passed
  // ELF files (the nodes' binaries and libraries) kept in memory while the probe runs.
  std::vector<std::string> resident;
};

// Exit code: 0 all passed, 77 not judgeable here (the VM cannot hold the cycle, or only
// timing-dependent checks failed while the cascade fell behind), else the failed checks.
int RunCascade(const CascadeOptions& options);

}  // namespace occ::vm_probe
