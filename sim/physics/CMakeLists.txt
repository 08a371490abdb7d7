# Physics of the robot on plate profiles (no LCM): see sim/README.md.
occ_library(occ_sim_physics
  SOURCES body_table.cc track.cc simulator.cc measures.cc run.cc
  DEPS occ_drivetrain_lib occ_kinematics occ_common Eigen3::Eigen)
target_include_directories(occ_sim_physics PUBLIC ${PROJECT_SOURCE_DIR})

occ_executable(occ_bench_sim NO_INSTALL SOURCES bench_sim_main.cc DEPS occ_sim_physics CLI11::CLI11)
# The hot loop: no errno checks around sqrt (never negative here), full optimisation.
target_compile_options(occ_sim_physics PRIVATE -fno-math-errno $<$<NOT:$<CONFIG:Debug>>:-O3>)
