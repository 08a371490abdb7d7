# A recorded lockstep run of the full graph replays identically through lcm-logplayer.
add_test(NAME replay_of_a_recorded_run_is_identical
         COMMAND ${OCC_NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.sh ${PROJECT_BINARY_DIR}
                 ${OCC_LCM_PREFIX}/bin)
set_tests_properties(replay_of_a_recorded_run_is_identical PROPERTIES LABELS integration
                     TIMEOUT 300 RUN_SERIAL TRUE
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
