# Motor bridge: LCM <-> CANopen CiA 402 for the four drives (see README.md).
occ_library(occ_motor_bridge_lib
  SOURCES motor_bridge_config.cc motor_bridge.cc motor_bridge_lcm.cc estop_latch.cc
  DEPS occ_canopen occ_common)
occ_executable(occ_motor_bridge SOURCES main.cc DEPS occ_motor_bridge_lib CLI11::CLI11)
occ_executable(occ_estop SOURCES estop_main.cc DEPS occ_common CLI11::CLI11)
