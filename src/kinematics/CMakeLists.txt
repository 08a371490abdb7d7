occ_library(occ_kinematics
  SOURCES profile.cc configuration.cc closed_forms.cc
  DEPS Eigen3::Eigen)

# The binary is occ_kinematics (./occ kinematics); the target name is taken by the library.
occ_executable(occ_kinematics_cli SOURCES kinematics_cli.cc DEPS occ_kinematics occ_common CLI11::CLI11)
set_target_properties(occ_kinematics_cli PROPERTIES OUTPUT_NAME occ_kinematics)
occ_executable(occ_bench_kinematics NO_INSTALL SOURCES bench_kinematics.cc DEPS occ_kinematics CLI11::CLI11)
