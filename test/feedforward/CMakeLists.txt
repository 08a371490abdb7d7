occ_test(feedforward_test SOURCES feedforward_controller_test.cc feedforward_revise_test.cc
                                feedforward_node_test.cc
         DEPS occ_feedforward_lib)

add_test(NAME feedforward_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:occ_feedforward>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(feedforward_smoke PROPERTIES LABELS unit TIMEOUT 30)

# ./occ announce against a running feedforward: taken when valid, refused (exit 2) before it
# is sent otherwise.
add_test(NAME feedforward_operator_announce
         COMMAND ${OCC_NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/announce_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/.venv/bin/python
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(feedforward_operator_announce PROPERTIES LABELS integration TIMEOUT 60)
