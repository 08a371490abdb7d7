# Tools that read recorded runs.
occ_library(occ_run_measures SOURCES run_measures.cc
            DEPS occ_common occ_drivetrain_lib occ_sim_physics occ_kinematics nlohmann_json::nlohmann_json)
occ_executable(occ_measure SOURCES measure_main.cc DEPS occ_run_measures CLI11::CLI11)
occ_executable(occ_record SOURCES record_main.cc DEPS occ_common CLI11::CLI11)
occ_executable(occ_bringup SOURCES bringup_main.cc DEPS occ_common CLI11::CLI11)
