occ_test(common_config_test SOURCES config_test.cc robot_config_test.cc DEPS occ_common)
occ_test(common_lcm_memq_test SOURCES lcm_memq_test.cc DEPS occ_common)
occ_test(common_tick_join_test SOURCES tick_join_test.cc DEPS occ_common)
occ_test(common_tick_clock_test SOURCES tick_clock_test.cc DEPS occ_common)
occ_test(common_share_test SOURCES share_test.cc DEPS occ_common)

occ_executable(occ_lcm_exchange NO_INSTALL SOURCES lcm_exchange_tool.cc DEPS occ_common)

# Two processes exchange a typed message over udpm inside a private network namespace.
add_test(NAME lcm_udpm_two_processes_in_netns
         COMMAND ${OCC_NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/two_process_exchange.sh
                 $<TARGET_FILE:occ_lcm_exchange>)
set_tests_properties(lcm_udpm_two_processes_in_netns PROPERTIES LABELS integration TIMEOUT 30)

# Every node binary resolves liblcm.so.1 to the venv's 1.5.3, never Debian's 1.3.1.
add_test(NAME lcm_links_venv_copy
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_lcm_linkage.sh ${OCC_LCM_LIBDIR}
                 $<TARGET_FILE:occ_lcm_exchange>)
set_tests_properties(lcm_links_venv_copy PROPERTIES LABELS integration TIMEOUT 30)

# The tree is formatted (.clang-format).
add_test(NAME source_format_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/format.sh --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(source_format_check PROPERTIES LABELS integration TIMEOUT 60)
