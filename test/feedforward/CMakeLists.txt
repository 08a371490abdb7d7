occ_test(feedforward_test SOURCES feedforward_controller_test.cc feedforward_node_test.cc
         DEPS occ_feedforward_lib)

add_test(NAME feedforward_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:occ_feedforward>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(feedforward_smoke PROPERTIES LABELS unit TIMEOUT 30)
