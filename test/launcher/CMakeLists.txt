occ_test(launcher_graph_test SOURCES graph_test.cc DEPS occ_launcher)
occ_executable(occ_test_node NO_INSTALL SOURCES test_node.cc DEPS occ_common CLI11::CLI11)

# Process supervision: ordered start, respawn, stop policies, SIGKILL, isolation refusal.
add_test(NAME launcher_supervision
         COMMAND ${OCC_NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/supervision_test.sh
                 $<TARGET_FILE:occ_launch> ${CMAKE_CURRENT_SOURCE_DIR}/graphs)
set_tests_properties(launcher_supervision PROPERTIES LABELS integration TIMEOUT 120
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME launcher_refuses_shared_network_for_simulator
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/isolation_refusal_test.sh
                 $<TARGET_FILE:occ_launch> ${CMAKE_CURRENT_SOURCE_DIR}/graphs)
set_tests_properties(launcher_refuses_shared_network_for_simulator PROPERTIES LABELS integration
                     TIMEOUT 30 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME launcher_systemd_units_verify
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_test.sh $<TARGET_FILE:occ_launch>
                 ${PROJECT_SOURCE_DIR}/config/graphs)
set_tests_properties(launcher_systemd_units_verify PROPERTIES LABELS integration TIMEOUT 60
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Two hosts (network namespaces joined by a veth pair): the same results as one host.
add_test(NAME two_hosts_on_a_veth_lan_equal_one_host
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_host_test.sh ${PROJECT_BINARY_DIR})
# It compares two lockstep runs (timing-independent by design); it runs alone.
set_tests_properties(two_hosts_on_a_veth_lan_equal_one_host
                     PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL TRUE
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# occ_launch --check on every shipped graph, and on broken copies of the robot's graph.
add_test(NAME launcher_checks_every_graph
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/graph_check_test.sh $<TARGET_FILE:occ_launch>
                 ${PROJECT_SOURCE_DIR}/config/graphs)
set_tests_properties(launcher_checks_every_graph PROPERTIES LABELS integration TIMEOUT 120
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The robot graph and the base station on two hosts, the real motor bridge driving emulated
# drives: a 0.2 m drive, then every node killed five times while driving (timing-bound:
# respawn <= 500 ms, stop <= 100 ms); it runs alone.
add_test(NAME robot_graph_on_two_hosts_survives_kills
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robot_graph_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(robot_graph_on_two_hosts_survives_kills
                     PROPERTIES LABELS integration TIMEOUT 400 RUN_SERIAL TRUE
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# ./occ drive as an operator uses it: keys in a pseudo-terminal drive, announce, e-stop and
# release the simulated robot; judged from the recording.
add_test(NAME drive_graph_keyboard_in_pty
         COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/drive_pty_test.py
                 ${PROJECT_BINARY_DIR})
# Real time, with the simulator's 20 ms command watchdog: a loaded host would starve the
# cascade past it and the robot would stop, as the real one would; it runs alone.
set_tests_properties(drive_graph_keyboard_in_pty PROPERTIES LABELS integration TIMEOUT 120
                     RUN_SERIAL TRUE WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
