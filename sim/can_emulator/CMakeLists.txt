# CAN drive emulator: four CiA 402 drives on a frame transport (see README.md). Their
# motors run on the simulator's physics where sim/physics is part of the tree.
set(OCC_CAN_EMULATOR_SOURCES plant.cc emulated_drive.cc can_emulator.cc plant_factory.cc)
set(OCC_CAN_EMULATOR_DEPS occ_canopen)
if(EXISTS ${PROJECT_SOURCE_DIR}/sim/physics/CMakeLists.txt)
  list(APPEND OCC_CAN_EMULATOR_SOURCES physics_plant.cc)
  list(APPEND OCC_CAN_EMULATOR_DEPS occ_sim_physics)
  set(OCC_HAVE_SIM_PHYSICS ON)
endif()
occ_library(occ_can_emulator SOURCES ${OCC_CAN_EMULATOR_SOURCES} DEPS ${OCC_CAN_EMULATOR_DEPS})
target_include_directories(occ_can_emulator PUBLIC ${PROJECT_SOURCE_DIR}/sim ${PROJECT_SOURCE_DIR})
if(OCC_HAVE_SIM_PHYSICS)
  target_compile_definitions(occ_can_emulator PUBLIC OCC_HAVE_SIM_PHYSICS)
endif()
occ_executable(occ_can_emulator_bin SOURCES main.cc
  DEPS occ_can_emulator occ_motor_bridge_lib CLI11::CLI11)
set_target_properties(occ_can_emulator_bin PROPERTIES OUTPUT_NAME occ_can_emulator)
