# CAN drive emulator: four CiA 402 drives on a frame transport (see README.md).
occ_library(occ_can_emulator
  SOURCES plant.cc emulated_drive.cc can_emulator.cc
  DEPS occ_canopen)
target_include_directories(occ_can_emulator PUBLIC ${PROJECT_SOURCE_DIR}/sim)
