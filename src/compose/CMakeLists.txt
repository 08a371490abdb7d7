# In-process composition of the stage libraries with the simulator (README.md).
occ_library(occ_compose SOURCES composition.cc modes.cc removable.cc
            DEPS occ_planar_control_lib occ_feedforward_lib occ_feedback_lib occ_drivetrain_lib
                 occ_sim_node occ_sim_physics occ_common)
occ_executable(occ_compose_run NO_INSTALL SOURCES compose_run.cc
               DEPS occ_compose CLI11::CLI11 nlohmann_json::nlohmann_json)
# The feedback's results page (docs/results/feedback.md).
occ_executable(occ_feedback_results NO_INSTALL SOURCES results_main.cc DEPS occ_compose CLI11::CLI11)
# Chosen stages' node objects in one process (README.md, config/graphs/sim_composed.yaml).
occ_executable(occ_composed SOURCES composed_main.cc
               DEPS occ_feedback_lib occ_planar_control_lib occ_feedforward_lib
                    occ_drivetrain_lib CLI11::CLI11)
