# occ_measure's summary JSON: escaped paths, NaN as null.
occ_test(tools_run_json_test SOURCES run_json_test.cc
         DEPS occ_run_measures nlohmann_json::nlohmann_json)

# ./occ replay (tools/replay.py): the inputs of a recorded run of the simulator graph,
# played with the real lcm-logplayer into fresh control nodes, give every recorded output
# tick by tick. Exits 77 (skipped) when the machine is too busy to record every input of
# the run three times in a row. Two graph runs with recorders: it runs alone.
add_test(NAME replay_reproduces_recorded_run
         COMMAND ${OCC_NETNS_RUN} ${PROJECT_SOURCE_DIR}/tools/replay_check.sh ${PROJECT_BINARY_DIR}
                 ${OCC_LCM_PREFIX}/bin)
set_tests_properties(replay_reproduces_recorded_run PROPERTIES LABELS integration TIMEOUT 240
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# occ_record keeps every message of a burst that lcm-logger's default queue can drop.
add_test(NAME record_keeps_every_message_of_a_burst
         COMMAND ${OCC_NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/record_burst_test.sh
                 ${PROJECT_BINARY_DIR} ${OCC_LCM_PREFIX}/bin ${PROJECT_SOURCE_DIR}/.venv/bin/python)
set_tests_properties(record_keeps_every_message_of_a_burst PROPERTIES LABELS integration TIMEOUT 60)

# A crafted run folder makes ./occ replay run nothing (run.json is data).
add_test(NAME replay_refuses_crafted_run_folder
         COMMAND ${PROJECT_SOURCE_DIR}/test/tools/replay_refuses_crafted_run_test.sh
                 ${PROJECT_BINARY_DIR})
set_tests_properties(replay_refuses_crafted_run_folder PROPERTIES LABELS integration TIMEOUT 60
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Every ./occ command answers --help with its own options and no side effect.
add_test(NAME occ_every_command_answers_help
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/occ_help_test.sh)
set_tests_properties(occ_every_command_answers_help PROPERTIES TIMEOUT 300
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# A damaged log (truncated, a broken sync word, a short payload) stops ./occ report and
# ./occ replay with an error naming the file, the event and its byte offset: no verdict.
add_test(NAME damaged_log_stops_report_and_replay
         COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python
                 ${CMAKE_CURRENT_SOURCE_DIR}/damaged_log_test.py ${PROJECT_BINARY_DIR})
set_tests_properties(damaged_log_stops_report_and_replay PROPERTIES LABELS integration
                     TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# ./occ export: a log of every channel to MCAP, read back with the mcap reader (every
# message, in order, every field equal to the LCM decode, each fitting its JSON Schema) and
# to CSV; a damaged log stops it with the file and byte offset, nothing written. Exits 77
# (skipped) only if the mcap package is missing from the venv.
add_test(NAME export_writes_mcap_and_csv
         COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python
                 ${CMAKE_CURRENT_SOURCE_DIR}/export_test.py ${PROJECT_BINARY_DIR})
set_tests_properties(export_writes_mcap_and_csv PROPERTIES LABELS integration TIMEOUT 60
                     SKIP_RETURN_CODE 77 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# ./occ bringup --sign-check on emulated drives behind the real bridge (private network).
add_test(NAME bringup_sign_check_on_emulated_drives
         COMMAND ${OCC_NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/bringup_sign_check_test.sh
                 ${PROJECT_BINARY_DIR})
set_tests_properties(bringup_sign_check_on_emulated_drives PROPERTIES LABELS integration
                     TIMEOUT 90 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# ./occ report on a run of the robot graph without a simulator: the robot graph on emulated
# drives (one private network namespace) drives straight_0p2m with an e-stop, a release and
# an announcement; the report's robot_summary.json holds the four motors' speed errors
# (steady within 1 %), the e-stop episode, the edge on the leading wheels' travel, the nodes'
# health and no simulator-only measure. Timing-bound drive: it runs alone.
add_test(NAME report_measures_robot_run_without_simulator
         COMMAND ${OCC_NETNS_RUN} ${PROJECT_SOURCE_DIR}/.venv/bin/python
                 ${CMAKE_CURRENT_SOURCE_DIR}/report_robot_run_test.py ${PROJECT_BINARY_DIR})
set_tests_properties(report_measures_robot_run_without_simulator PROPERTIES LABELS integration
                     TIMEOUT 120 RUN_SERIAL TRUE WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# cmake --install into a temporary prefix; the install runs on its own (checkout, build tree
# and venv hidden): occ_calibrate --help, the simulator graph, find_package(occ CONFIG).
add_test(NAME install_runs_without_the_checkout
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install_runs_without_the_checkout PROPERTIES LABELS integration
                     TIMEOUT 180 RUN_SERIAL TRUE)
