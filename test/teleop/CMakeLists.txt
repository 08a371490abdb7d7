occ_test(teleop_test
         SOURCES mission_test.cc gamepad_mapper_test.cc keyboard_test.cc teleop_node_test.cc
         DEPS occ_teleop_lib)

add_test(NAME teleop_smoke
         COMMAND ${PROJECT_SOURCE_DIR}/test/planar_control/smoke_test.sh
                 $<TARGET_FILE:occ_teleop> publish_rate_hz
                 "publish_rate_hz: 0.1\n" --source mission --mission config/missions/straight_turn_stop.yaml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(teleop_smoke PROPERTIES LABELS unit TIMEOUT 30)
# A bad mission file is rejected naming file and key.
add_test(NAME teleop_smoke_bad_mission
         COMMAND sh -c "printf 'segments:\\n  - {linear_speed_m_s: 0.02}\\n' > $<TARGET_FILE_DIR:occ_teleop>/bad_mission.yaml; $<TARGET_FILE:occ_teleop> --lcm-url memq:// --source mission --mission $<TARGET_FILE_DIR:occ_teleop>/bad_mission.yaml 2>&1 | grep -q 'bad_mission.yaml: segments\\[0\\].duration_s'"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(teleop_smoke_bad_mission PROPERTIES LABELS unit TIMEOUT 30)
