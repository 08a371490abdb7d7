occ_library(occ_common
  SOURCES config.cc robot_config.cc node.cc node_flags.cc lcm_log.cc stage.cc stage_lcm.cc tick_join.cc
          estop.cc share.cc
  DEPS occ_lcmtypes yaml-cpp spdlog::spdlog Eigen3::Eigen Threads::Threads CLI11::CLI11)
