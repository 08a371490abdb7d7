occ_test(feedback_controller_test SOURCES feedback_controller_test.cc DEPS occ_feedback_lib)
add_test(NAME feedback_binary_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh $<TARGET_FILE:occ_feedback>)
set_tests_properties(feedback_binary_smoke PROPERTIES LABELS integration TIMEOUT 30
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
occ_test(feedback_targets_test SOURCES feedback_targets_test.cc DEPS occ_compose
         LABELS integration)
