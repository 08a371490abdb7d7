# Message types: C++ headers for every process, Python modules for the tools, and a jar for
# lcm-spy where Java is found. Installed by cmake/install.cmake and here.
file(GLOB OCC_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(OCC_LCM_JAVA_ARGS "")
if(OCC_HAVE_JAVA)
  set(OCC_LCM_JAVA_ARGS JAVA_SOURCES occ_lcm_java_sources)
endif()
lcm_wrap_types(
  CPP11
  CPP_HEADERS occ_lcm_cpp_headers
  PYTHON_SOURCES occ_lcm_python_sources
  ${OCC_LCM_JAVA_ARGS}
  DESTINATION ${PROJECT_BINARY_DIR}/lcmtypes
  ${OCC_LCM_FILES})
lcm_add_library(occ_lcmtypes CPP ${occ_lcm_cpp_headers})
target_include_directories(occ_lcmtypes INTERFACE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/lcmtypes>
                                                  $<INSTALL_INTERFACE:include>)
target_link_libraries(occ_lcmtypes INTERFACE lcm)
set_target_properties(occ_lcmtypes PROPERTIES EXPORT_NAME lcmtypes)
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

install(FILES ${occ_lcm_cpp_headers} DESTINATION include/occ)
install(FILES ${occ_lcm_python_sources} DESTINATION lib/python3/dist-packages/occ)
if(OCC_HAVE_JAVA)
  # can_status_t has a field named `interface`, a Java keyword: lcm-gen's Java does not
  # compile, and renaming the field would change the type's fingerprint (recorded logs).
  # lcm-spy shows that channel undecoded.
  list(FILTER occ_lcm_java_sources EXCLUDE REGEX "/can_status_t\\.java$")
  add_jar(occ_lcmtypes_java SOURCES ${occ_lcm_java_sources} INCLUDE_JARS lcm-java
          OUTPUT_NAME occ_lcmtypes)
  install_jar(occ_lcmtypes_java DESTINATION share/java)
endif()
