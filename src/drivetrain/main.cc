// occ_drivetrain: motor side <-> wheel side, the only place that knows gear and signs.
//   in:  OCC_MOTOR_STATE  motor_state_t  the tick: -> OCC_WHEEL_STATE, and the hold check
//   in:  OCC_WHEEL_FB     wheel_speeds_t final set-points (--setpoint-channel)
//   out: OCC_WHEEL_STATE  wheel_state_t  angle, rim speed, torque, positive = forward
//   out: OCC_MOTOR_CMD    motor_cmd_t    limited motor targets; zero while holding
#include "drivetrain/drivetrain_stage.h"

int main(int argc, char** argv) {
  const std::unique_ptr<occ::Stage> stage = occ::drivetrain::MakeDrivetrainStage();
  return occ::RunStageMain(
      *stage, "OCC drivetrain manager: motor state -> wheel state, set-points -> motor commands",
      argc, argv);
}
