occ_test(composition_test SOURCES composition_test.cc DEPS occ_compose)
occ_test(compose_modes_test SOURCES modes_test.cc DEPS occ_compose)
add_test(NAME feedback_results_binary_help COMMAND $<TARGET_FILE:occ_feedback_results> --help)
set_tests_properties(feedback_results_binary_help PROPERTIES LABELS integration TIMEOUT 30)
add_test(NAME composed_binary_help COMMAND $<TARGET_FILE:occ_composed> --help)
set_tests_properties(composed_binary_help PROPERTIES LABELS integration TIMEOUT 30)
# One process with every stage gives the separate nodes' motor commands tick by tick.
add_test(NAME composed_stages_equal_separate_nodes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/composed_equals_separate_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(composed_stages_equal_separate_nodes PROPERTIES LABELS integration
                     TIMEOUT 300 RUN_SERIAL TRUE WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
