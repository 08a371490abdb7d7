// occ_feedforward: obstacle-aware wheel speed set-points (thesis ch. 3, docs/DESIGN.md §2).
//   in:  --input (OCC_WHEEL_PLAN) wheel_speeds_t  the plan; one output per plan
//   in:  OCC_WHEEL_STATE wheel_state_t  encoder angles: the leading pair's travel
//   in:  OCC_OBSTACLE    obstacle_t     announcements (kind, gamma, size/spec, distance)
//   out: --output (OCC_WHEEL_FF) wheel_speeds_t, OCC_FF_STATUS feedforward_status_t,
//        OCC_HEALTH health_t (rejected = bad announcements/plans/state, stale = old state)
#include "feedforward/feedforward_stage.h"

int main(int argc, char** argv) {
  const std::unique_ptr<occ::Stage> stage = occ::ff::MakeFeedforwardStage();
  return occ::RunStageMain(
      *stage, "OCC feedforward: plan + encoders + obstacle announcements -> wheel set-points", argc,
      argv);
}
