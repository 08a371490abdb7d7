occ_library(occ_feedback_lib SOURCES feedback_controller.cc feedback_config.cc feedback_lcm.cc feedback_node.cc
            feedback_stage.cc
            DEPS occ_common)
occ_executable(occ_feedback SOURCES main.cc DEPS occ_feedback_lib CLI11::CLI11)
