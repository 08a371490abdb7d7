occ_test(drivetrain_test
         SOURCES drivetrain_model_test.cc drivetrain_manager_test.cc drivetrain_node_test.cc
         DEPS occ_drivetrain_lib)

add_test(NAME drivetrain_smoke
         COMMAND ${PROJECT_SOURCE_DIR}/test/planar_control/smoke_test.sh
                 $<TARGET_FILE:occ_drivetrain> --config max_jerk_m_s3
                 "max_speed_m_s: 0.1\nmax_accel_m_s2: 0.5\nmax_jerk_m_s3: -5\nsetpoint_timeout_s: 0.02\n"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(drivetrain_smoke PROPERTIES LABELS unit TIMEOUT 30)
# A bad calibration file is rejected naming file and key.
add_test(NAME drivetrain_smoke_bad_calibration
         COMMAND ${PROJECT_SOURCE_DIR}/test/planar_control/smoke_test.sh
                 $<TARGET_FILE:occ_drivetrain> --calibration "motors\\[1\\].sign"
                 "motors:\n  - {}\n  - {sign: 2}\n  - {}\n  - {}\n"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(drivetrain_smoke_bad_calibration PROPERTIES LABELS unit TIMEOUT 30)
