find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBEVDEV REQUIRED IMPORTED_TARGET libevdev)

occ_library(occ_teleop_lib
  SOURCES mission.cc mission_runner.cc gamepad_mapper.cc keyboard_mapper.cc teleop_config.cc
          operator_actions.cc
          gamepad_device.cc raw_terminal.cc teleop_lcm.cc teleop_node.cc
  DEPS occ_common PkgConfig::LIBEVDEV)
occ_executable(occ_teleop SOURCES main.cc DEPS occ_teleop_lib CLI11::CLI11)
