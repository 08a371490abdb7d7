# Real SocketCAN tests: Debian's kernel in QEMU with vcan (docs/DESIGN.md §5). The kernel
# package is downloaded at test time into the build tree's qemu-cache (never installed).
occ_executable(occ_can_vm_probe NO_INSTALL SOURCES vm_probe.cc vm_cascade.cc
  DEPS occ_common occ_drivetrain_lib occ_teleop_lib CLI11::CLI11)
# The cascade stage's bound comes from the first-order plant's time constant (plant.h).
target_include_directories(occ_can_vm_probe PRIVATE ${PROJECT_SOURCE_DIR}/sim)

# The scenario runs once per plant in one boot: the first-order plant, and the
# simulator's physics where it is part of the tree.
set(OCC_VM_PLANTS first-order)
if(EXISTS ${PROJECT_SOURCE_DIR}/sim/physics/CMakeLists.txt)
  set(OCC_VM_PLANTS "first-order physics")
endif()

add_test(NAME motor_bridge_vcan_in_qemu
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm_run.sh ${PROJECT_BINARY_DIR}/qemu-cache
                 ${CMAKE_CURRENT_SOURCE_DIR}/bridge_in_vm.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE_DIR:occ_motor_bridge> $<TARGET_FILE:occ_can_vm_probe>
                 "${OCC_VM_PLANTS}")
set_tests_properties(motor_bridge_vcan_in_qemu PROPERTIES
  LABELS integration TIMEOUT 180 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
