# Calibration: residual Jacobians against numeric differentiation, log damage handling,
# and the end-to-end identification of a simulated robot with known constants.
occ_test(calib_test SOURCES calib_unit_test.cc DEPS occ_calib occ_feedforward_lib occ_sim_physics)
occ_test(calib_sim_test SOURCES calib_sim_test.cc DEPS occ_calib occ_sim_physics occ_drivetrain_lib yaml-cpp
         LABELS integration)
target_compile_definitions(calib_sim_test PRIVATE OCC_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
occ_test(calib_feedback_sim_test SOURCES calib_feedback_sim_test.cc
         DEPS occ_calib occ_compose occ_feedback_lib yaml-cpp LABELS integration)
target_compile_definitions(calib_feedback_sim_test PRIVATE OCC_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
