# Simulator tests: unit tests of the physics (also run under ASan+UBSan), validation runs
# over whole tracks (integration: many simulated seconds), the node on memq:// and the
# binary's smoke test.
occ_test(sim_physics_test SOURCES physics_test.cc DEPS occ_sim_physics)
occ_test(sim_validation_test SOURCES validation_test.cc DEPS occ_sim_physics LABELS integration)
occ_test(sim_node_test SOURCES node_test.cc DEPS occ_sim_node)

add_test(NAME sim_binary_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_smoke.sh $<TARGET_FILE:occ_sim>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(sim_binary_smoke PROPERTIES LABELS integration TIMEOUT 60)

# The uncontrolled reference run as two processes in lockstep over udpm, in a private
# network namespace.
occ_executable(occ_sim_equal_drive NO_INSTALL SOURCES uncontrolled_drive_tool.cc
               DEPS occ_sim_physics occ_common CLI11::CLI11)
add_test(NAME sim_uncontrolled_reference_lockstep_in_netns
         COMMAND ${OCC_NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/uncontrolled_lockstep.sh
                 $<TARGET_FILE:occ_sim> $<TARGET_FILE:occ_sim_equal_drive>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(sim_uncontrolled_reference_lockstep_in_netns
                     PROPERTIES LABELS integration TIMEOUT 300)
