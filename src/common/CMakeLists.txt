occ_library(occ_common
  SOURCES config.cc robot_config.cc node.cc node_flags.cc lcm_log.cc stage.cc stage_lcm.cc tick_join.cc
          estop.cc share.cc
  DEPS occ_lcmtypes yaml-cpp spdlog::spdlog Eigen3::Eigen Threads::Threads CLI11::CLI11)
# Installed as occ::common (cmake/install.cmake): headers under include/occ/common.
target_include_directories(occ_common PUBLIC $<INSTALL_INTERFACE:include/occ>)
set_target_properties(occ_common PROPERTIES EXPORT_NAME common)
