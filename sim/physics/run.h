// Open-loop drives of the simulator for tests, the benchmark and the reference run:
// equal set speeds (uncontrolled), set speeds that follow the exact motor ratio q_m from
// ground truth, or q_m followed in position (equal wind-up), recorded into §8 measure
// samples.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "drivetrain/drivetrain_model.h"
#include "sim/physics/measures.h"
#include "sim/physics/simulator.h"

namespace occ::sim {

// Wheel torque as the drivetrain computes it from a motor-state current (docs/DESIGN.md §8):
// current x k_t x gear ratio x efficiency (nominal values, drivetrain::NominalWheelTorque),
// positive = forward.
double WheelTorqueFromCurrent(const RobotConfig& robot, int motor, double current_a);

// Every motor at the rim speed `speed_m_s` (motor side, motor sign).
std::array<double, kNumWheels> EqualTargets(const RobotConfig& robot, double speed_m_s);

// Motor targets that follow the geometry exactly at the simulator's true position
// (ground truth, predicted to the middle of the coming tick): each motor's encoder rate
// dpsi_i/dsigma = (ds_i/dsigma)/r + dtheta/dsigma, scaled so that the faster pair turns at
// speed_m_s / r (docs/DESIGN.md §2: the faster pair leads). The ratio is q_m.
std::array<double, kNumWheels> ExactRatioTargets(const Simulator& sim, double speed_m_s);

// q_m followed in position (ground truth, a validation reference, not a controller).
// Speed targets alone let each motor's deviation from the geometry,
//   x_i = motor angle travelled - N * (ds_i / r + dtheta) integrated along the true path,
// grow as N (dpsi_i/dsigma) * (commanded - true sigma travel): the springs then share the
// load in proportion to each pair's Jacobian, and where those differ (a convex apex) the
// pairs fight. This drive keeps every x_i equal instead (equal spring wind-up = equal
// spring torque, up to creep): target_i = N j_i sigma_rate + N j_lead (commanded - true
// sigma_rate) + K (mean x - x_i), with j = dpsi/dsigma. The leading (faster) pair's target
// is exactly the exact-ratio speed; the others follow the body's true motion plus the
// same wind-up rate. K removes what the drives' own lag leaves (sim/README.md).
class ExactPositionDrive {
 public:
  explicit ExactPositionDrive(const Simulator& sim);
  std::array<double, kNumWheels> Targets(const Simulator& sim, double speed_m_s);
  // Deviations x_i of the last Targets() call [rad, motor side, forward sign].
  const std::array<double, kNumWheels>& deviation_rad() const { return deviation_rad_; }
  double correction_gain_1_s() const { return gain_1_s_; }

 private:
  drivetrain::DrivetrainModel model_;  // gear ratio and motor signs (nominal)
  double gain_1_s_ = 0.0;
  double sigma_prev_m_ = 0.0;
  bool first_ = true;
  BodyPose start_;
  std::array<double, kNumWheels> start_angle_rad_{};
  std::array<double, kNumWheels> deviation_rad_{};
};

// The slowest closed-loop pole of one drive's PI position hold (rotor inertia, kp and
// the back-EMF as damping, ki and the drivetrain spring as stiffness) [1/s].
double DriveHoldPole(const RobotConfig& robot);

// What every simulated run records, whoever steps the simulator (RunTrack below,
// compose::Run for the composed cascade).
struct LoopResult {
  std::vector<MeasureSample> samples;                 // one per tick
  std::array<double, kNumWheels> motor_travel_rad{};  // published positions, motor side and sign
  double real_distance_m = 0.0;  // net wheel-centre travel along the path (Table D.1's d_real)
  bool finished = false;
  bool stalled = false;  // the leading centre gained no 0.1 mm in 5 s of sample time
  double sim_s = 0.0;
};

// The one run loop: calls `step` (advances `sim` by one tick and returns that tick's
// sample) until the track is finished, the robot stalls or max_time_s of simulated time
// has passed.
LoopResult RunLoop(const Simulator& sim, double max_time_s,
                   const std::function<MeasureSample()>& step);

enum class Drive { kEqual, kExactRatio, kExactPosition };

struct RunResult {
  std::vector<MeasureSample> samples;
  std::vector<Truth> truths;                          // one per tick, if requested
  std::array<double, kNumWheels> motor_travel_rad{};  // from the published positions
  double real_distance_m = 0.0;  // net wheel-centre travel along the path (Table D.1's d_real)
  bool finished = false;
  bool stalled = false;  // no forward progress for 5 s
  double wall_s = 0.0;
  double sim_s = 0.0;
};

// Steps until the track is finished, the robot stalls, or max_time_s.
RunResult RunTrack(Simulator* sim, Drive drive, double speed_m_s, double max_time_s,
                   bool keep_truth = false);

}  // namespace occ::sim

// ---- The reported wheel torque rebuilt from ground truth, term by term -----------------
// (sim/README.md "Validation 4"; occ_bench_sim --decompose)

namespace occ::sim {

// The terms between a drivetrain's spring torque and its current-based reading, in the
// order they are added.
enum TorqueTerm : int {
  kSpringTerm = 0,       // tau_s, the ground truth (Truth::spring_torque_nm)
  kEfficiencyDirection,  // the gear's efficiency by power-flow direction
  kNominalReading,       // read with the nominal k_t and eta instead of the motor's own
  kMotorFriction,        // + the motor's viscous and Coulomb friction
  kRotorAcceleration,    // + the rotor's acceleration torque: the full rebuild
  kNumTorqueTerms
};

// Short name of a term ("spring", "efficiency", ...).
const char* TorqueTermName(int term);

// Per tick of a run kept with its truth (RunTrack(..., keep_truth = true)), the partial
// sums up to each TorqueTerm as §8 measure samples (time and wheel-centre travel copied
// from run.samples), so that MeasureEdge gives the fight of every partial sum. The last
// (kRotorAcceleration) is the wheel torque the drive would report without current noise,
// rebuilt from the motion and the spring torques alone, never from the current:
// run.samples minus it is the current noise plus what the tick cannot resolve (see
// run.cc). `sim` is the simulator the run was made with (its motors' drawn parameters).
std::array<std::vector<MeasureSample>, kNumTorqueTerms> DecomposeReportedTorque(
    const Simulator& sim, const RunResult& run);

}  // namespace occ::sim
// ---- end of the torque decomposition ---------------------------------------------------
