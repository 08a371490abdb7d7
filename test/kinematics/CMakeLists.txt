occ_test(kinematics_test SOURCES configuration_test.cc closed_forms_test.cc DEPS occ_kinematics)

add_test(NAME kinematics_cli_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_smoke.sh $<TARGET_FILE:occ_kinematics_cli>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(kinematics_cli_smoke PROPERTIES LABELS unit TIMEOUT 30)
