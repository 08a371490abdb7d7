occ_test(kinematics_test SOURCES configuration_test.cc closed_forms_test.cc DEPS occ_kinematics)
