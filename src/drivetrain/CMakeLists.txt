occ_library(occ_drivetrain_lib
  SOURCES drivetrain_model.cc setpoint_shaper.cc drivetrain_manager.cc drivetrain_lcm.cc
          drivetrain_node.cc drivetrain_stage.cc
  DEPS occ_common)
occ_executable(occ_drivetrain SOURCES main.cc DEPS occ_drivetrain_lib CLI11::CLI11)
