add_test(NAME bench_relay_help COMMAND $<TARGET_FILE:occ_bench_relay> --help)
add_test(NAME bench_help COMMAND $<TARGET_FILE:occ_bench> --help)
set_tests_properties(bench_relay_help bench_help PROPERTIES LABELS integration TIMEOUT 30)
# A short run: every figure in a well-formed bench.json (no assertion on speed).
add_test(NAME bench_short_run_writes_every_figure
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_short_run_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(bench_short_run_writes_every_figure PROPERTIES LABELS integration
                     TIMEOUT 300 RUN_SERIAL TRUE WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
