occ_library(occ_feedforward_lib
  SOURCES feedforward_controller.cc feedforward_config.cc feedforward_lcm.cc feedforward_node.cc
          feedforward_stage.cc
  DEPS occ_kinematics occ_common)
occ_executable(occ_feedforward SOURCES main.cc DEPS occ_feedforward_lib CLI11::CLI11)
occ_executable(occ_bench_feedforward NO_INSTALL SOURCES bench_feedforward.cc DEPS occ_feedforward_lib CLI11::CLI11)
occ_executable(occ_announce SOURCES announce_main.cc DEPS occ_feedforward_lib CLI11::CLI11)
