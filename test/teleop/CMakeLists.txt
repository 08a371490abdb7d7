occ_test(teleop_test
         SOURCES mission_test.cc gamepad_mapper_test.cc keyboard_test.cc teleop_node_test.cc
                 operator_actions_test.cc
         DEPS occ_teleop_lib)

add_test(NAME teleop_smoke
         COMMAND ${PROJECT_SOURCE_DIR}/test/planar_control/smoke_test.sh
                 $<TARGET_FILE:occ_teleop> --config publish_rate_hz
                 "publish_rate_hz: 0.1\n" --source mission --mission config/missions/straight_turn_stop.yaml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(teleop_smoke PROPERTIES LABELS unit TIMEOUT 30)
# A bad mission file is rejected naming file and key.
add_test(NAME teleop_smoke_bad_mission
         COMMAND ${PROJECT_SOURCE_DIR}/test/planar_control/smoke_test.sh
                 $<TARGET_FILE:occ_teleop> --mission "segments\\[0\\].duration_s"
                 "segments:\n  - {linear_speed_m_s: 0.02}\n" --source mission
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(teleop_smoke_bad_mission PROPERTIES LABELS unit TIMEOUT 30)

# A real kernel input device: uinput pad read by GamepadNode through libevdev, inside
# QEMU (docs/DESIGN.md §5; this machine's kernel has no uinput). Skips (77) without QEMU,
# busybox-static or a downloadable kernel package.
add_executable(teleop_uinput_pad_check uinput_pad_check.cc)
target_link_libraries(teleop_uinput_pad_check PRIVATE occ_teleop_lib)
occ_target_defaults(teleop_uinput_pad_check)
add_test(NAME teleop_gamepad_uinput_in_qemu
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gamepad_vm_test.sh ${PROJECT_BINARY_DIR}/qemu-cache
                 $<TARGET_FILE:teleop_uinput_pad_check>)
# RUN_SERIAL: two TCG VMs on two cores starve each other (the CAN test then skips).
set_tests_properties(teleop_gamepad_uinput_in_qemu PROPERTIES LABELS integration TIMEOUT 300
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

# Keyboard teleop in a pseudo-terminal: raw mode, keys, quit, terminal restored (q, SIGTERM).
add_test(NAME teleop_keyboard_in_pty
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/keyboard_pty_test.py $<TARGET_FILE:occ_teleop>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(teleop_keyboard_in_pty PROPERTIES LABELS integration TIMEOUT 60)
