occ_test(motor_bridge_test SOURCES bridge_emulator_test.cc config_test.cc estop_test.cc
         DEPS occ_motor_bridge_lib occ_can_emulator)
if(EXISTS ${PROJECT_SOURCE_DIR}/sim/physics/CMakeLists.txt)
  occ_test(motor_bridge_physics_test SOURCES bridge_physics_test.cc
           DEPS occ_motor_bridge_lib occ_can_emulator)
endif()
