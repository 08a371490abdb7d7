// occ_feedback: front/rear torque-comparison feedback (see feedback_controller.h).
//   in:  OCC_WHEEL_STATE (torques, speeds; the tick clock)
//        --input set-points (default OCC_WHEEL_FF; OCC_WHEEL_PLAN without feedforward)
//   out: --output corrected set-points (default OCC_WHEEL_FB), same seq/utime as the input
//        OCC_FB_STATUS every tick; OCC_HEALTH at 10 Hz
//   Stale or non-finite wheel state: no correction, set-points pass through, counted.
#include "feedback/feedback_stage.h"

int main(int argc, char** argv) {
  const std::unique_ptr<occ::Stage> stage = occ::feedback::MakeFeedbackStage();
  return occ::RunStageMain(*stage, "OCC feedback: front/rear torque comparison", argc, argv);
}
