occ_library(occ_kinematics
  SOURCES profile.cc configuration.cc closed_forms.cc
  DEPS Eigen3::Eigen)
