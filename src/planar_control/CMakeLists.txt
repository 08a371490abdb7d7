occ_library(occ_planar_control_lib
  SOURCES planar_controller.cc planar_lcm.cc planar_node.cc planar_stage.cc
  DEPS occ_common)
occ_executable(occ_planar_control SOURCES main.cc DEPS occ_planar_control_lib CLI11::CLI11)
