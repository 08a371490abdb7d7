# Message types: C++ headers for every process, Python modules for the tools.
file(GLOB OCC_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
lcm_wrap_types(
  CPP11
  CPP_HEADERS occ_lcm_cpp_headers
  PYTHON_SOURCES occ_lcm_python_sources
  DESTINATION ${PROJECT_BINARY_DIR}/lcmtypes
  ${OCC_LCM_FILES})
lcm_add_library(occ_lcmtypes CPP ${occ_lcm_cpp_headers})
target_include_directories(occ_lcmtypes INTERFACE ${PROJECT_BINARY_DIR}/lcmtypes)
target_link_libraries(occ_lcmtypes INTERFACE lcm)
add_custom_target(occ_lcmtypes_python ALL DEPENDS ${occ_lcm_python_sources})
