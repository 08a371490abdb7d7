occ_test(planar_control_test SOURCES planar_controller_test.cc planar_node_test.cc
         DEPS occ_planar_control_lib)

add_test(NAME planar_control_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh $<TARGET_FILE:occ_planar_control>
                 --config teleop_timeout_s
                 "max_linear_speed_m_s: 0.1\nmax_angular_speed_rad_s: 1\nlinear_accel_m_s2: 0.1\nangular_accel_rad_s2: 1\nstop_linear_decel_m_s2: 0.2\nstop_angular_decel_rad_s2: 2\nteleop_timeout_s: -3\n"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(planar_control_smoke PROPERTIES LABELS unit TIMEOUT 30)

# Closed loop in simulation (issue 5 "Must show"), real binaries over udpm inside a
# private network namespace. Gated on the simulator target.
add_executable(occ_cascade_probe cascade_probe.cc)
target_link_libraries(occ_cascade_probe PRIVATE occ_common CLI11::CLI11)
occ_target_defaults(occ_cascade_probe)
if(TARGET occ_sim)
  foreach(scenario mission speed_output teleop_dies planar_dies)
    add_test(NAME cascade_sim_${scenario}
             COMMAND ${OCC_NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/cascade_sim_test.sh ${scenario}
                     $<TARGET_FILE_DIR:occ_sim> $<TARGET_FILE:occ_cascade_probe>)
    set_tests_properties(cascade_sim_${scenario} PROPERTIES LABELS integration TIMEOUT 120)
  endforeach()
endif()

# The same cascade composed in one process on memq:// with the physics library.
if(TARGET occ_sim_node)
  occ_test(cascade_memq_test SOURCES cascade_memq_test.cc
           DEPS occ_planar_control_lib occ_drivetrain_lib occ_teleop_lib occ_sim_node)
  occ_test(cascade_memq_mission_test SOURCES cascade_memq_test.cc
           DEPS occ_planar_control_lib occ_drivetrain_lib occ_teleop_lib occ_sim_node
           LABELS integration)
  target_compile_definitions(cascade_memq_mission_test PRIVATE CASCADE_FULL_MISSION)
endif()
