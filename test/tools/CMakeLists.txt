# ./occ replay (tools/replay.py): the inputs of a recorded run of the simulator graph,
# played with the real lcm-logplayer into fresh control nodes, give every recorded output
# tick by tick. Exits 77 (skipped) when the machine is too busy to record every input of
# the run three times in a row. Two graph runs with recorders: it runs alone.
add_test(NAME replay_reproduces_recorded_run
         COMMAND ${OCC_NETNS_RUN} ${PROJECT_SOURCE_DIR}/tools/replay_check.sh ${PROJECT_BINARY_DIR}
                 ${OCC_LCM_PREFIX}/bin)
set_tests_properties(replay_reproduces_recorded_run PROPERTIES LABELS integration TIMEOUT 240
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
