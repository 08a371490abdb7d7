# Motor bridge: LCM <-> CANopen CiA 402 for the four drives (see README.md).
occ_library(occ_motor_bridge
  SOURCES motor_bridge_config.cc motor_bridge.cc
  DEPS occ_canopen occ_common)
