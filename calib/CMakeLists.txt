# Calibration tool (calib/README.md): motor constants from recorded runs, with Ceres.
find_package(Ceres REQUIRED)
occ_library(occ_calib
  SOURCES run_data.cc solver_util.cc motor_fit.cc feedback_fit.cc calibration_file.cc
  DEPS occ_common occ_lcmtypes occ_feedforward_lib occ_drivetrain_lib Ceres::ceres)
target_include_directories(occ_calib PUBLIC ${PROJECT_SOURCE_DIR})
occ_executable(occ_calibrate SOURCES main.cc DEPS occ_calib occ_feedback_lib CLI11::CLI11)
occ_executable(occ_bench_calibrate NO_INSTALL SOURCES bench_calibrate_main.cc
               DEPS occ_calib occ_sim_node occ_teleop_lib occ_planar_control_lib CLI11::CLI11)
