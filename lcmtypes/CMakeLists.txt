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

# JSON Schemas of the types for ./occ export (MCAP with JSON messages): tools/lcm_schema.py
# writes lcmtypes/schemas/<type>.json from the same .lcm files, with the venv's python.
set(OCC_LCM_SCHEMA_DIR ${PROJECT_BINARY_DIR}/lcmtypes/schemas)
set(occ_lcm_schemas)
foreach(lcm_file ${OCC_LCM_FILES})
  get_filename_component(lcm_type ${lcm_file} NAME_WE)
  list(APPEND occ_lcm_schemas ${OCC_LCM_SCHEMA_DIR}/${lcm_type}.json)
endforeach()
add_custom_command(
  OUTPUT ${occ_lcm_schemas}
  COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR}/tools/lcm_schema.py
          --out ${OCC_LCM_SCHEMA_DIR} ${OCC_LCM_FILES}
  COMMAND ${CMAKE_COMMAND} -E touch ${occ_lcm_schemas}
  DEPENDS ${OCC_LCM_FILES} ${PROJECT_SOURCE_DIR}/tools/lcm_schema.py
  COMMENT "JSON Schemas of the LCM types"
  VERBATIM)
add_custom_target(occ_lcm_schemas ALL DEPENDS ${occ_lcm_schemas})
