// occ_planar_control: operator command -> four wheel speed set-points (thesis §4.2.3).
//   in:  OCC_TELEOP       teleop_t       latest operator command (v, omega, deadman)
//   in:  OCC_WHEEL_STATE  wheel_state_t  the tick clock: one plan per tick
//   out: OCC_WHEEL_PLAN   wheel_speeds_t rim speeds v -/+ omega*w, seq/utime of the tick
//   out: OCC_HEALTH       health_t       10 Hz; rejected = bad commands, stale = stale ticks
#include "planar_control/planar_stage.h"

int main(int argc, char** argv) {
  const std::unique_ptr<occ::Stage> stage = occ::planar::MakePlanarStage();
  return occ::RunStageMain(
      *stage, "OCC planar control: (v, omega) from teleop -> four wheel speeds per tick", argc,
      argv);
}
