add_subdirectory(common)
# Process folders are added here as they land: each is a library + a thin main.
foreach(dir kinematics feedforward feedback planar_control drivetrain teleop motor_bridge canopen launcher tools compose bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
