# CAN drive emulator: four CiA 402 drives on a frame transport (see README.md).
occ_library(occ_can_emulator
  SOURCES plant.cc emulated_drive.cc can_emulator.cc plant_factory.cc
  DEPS occ_canopen)
target_include_directories(occ_can_emulator PUBLIC ${PROJECT_SOURCE_DIR}/sim)
occ_executable(occ_can_emulator_bin SOURCES main.cc
  DEPS occ_can_emulator occ_motor_bridge_lib CLI11::CLI11)
set_target_properties(occ_can_emulator_bin PROPERTIES OUTPUT_NAME occ_can_emulator)
