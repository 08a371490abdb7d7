# The install tree (README.md "Install"): cmake --install build/default --prefix P
#   P/bin                  the nodes and user tools (occ_executable), lcm-logger; lcm-spy
#   P/lib                  liblcm.so.1: the venv's LCM that every binary links (RPATH
#                          $ORIGIN/../lib, nothing into the checkout); libocc_common.a
#   P/include              occ/*.hpp (message types), occ/common/*.h, lcm/*.h
#   P/lib/python3/dist-packages/occ   the message types for Python (needs `pip install lcm`)
#   P/share/java           occ_lcmtypes.jar and lcm-spy's jars, where Java is found
#   P/share/occ            config/ and sim/tracks/: the graphs' ${REPO} / ${OCC_SHARE}
#   P/lib/cmake/occ        find_package(occ CONFIG): occ::lcmtypes, occ::common
include(CMakePackageConfigHelpers)

set(OCC_EXEC_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                         WORLD_READ WORLD_EXECUTE)

# LCM from the venv (the wheel holds copies, not symlinks: the SONAME file is enough).
install(FILES ${OCC_LCM_LIBDIR}/liblcm.so.1 DESTINATION lib PERMISSIONS ${OCC_EXEC_PERMISSIONS})
install(DIRECTORY ${OCC_LCM_PREFIX}/include/lcm DESTINATION include)
install(PROGRAMS ${OCC_LCM_PREFIX}/bin/lcm-logger DESTINATION bin)  # occ_launch's recorder
if(OCC_HAVE_JAVA)
  install(PROGRAMS ${OCC_LCM_PREFIX}/bin/lcm-spy DESTINATION bin)
  install(FILES ${OCC_LCM_PREFIX}/share/java/lcm.jar
                ${OCC_LCM_PREFIX}/share/java/jchart2d-3.2.2.jar
                ${OCC_LCM_PREFIX}/share/java/xmlgraphics-commons-1.3.1.jar
                ${OCC_LCM_PREFIX}/share/java/jide-oss-2.9.7.jar
          DESTINATION share/java)
endif()

# What the nodes read: found through common/share.h.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config DESTINATION share/occ)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/tracks DESTINATION share/occ/sim)

# The package for people who write their own nodes.
file(GLOB OCC_COMMON_HEADERS ${PROJECT_SOURCE_DIR}/src/common/*.h)
install(FILES ${OCC_COMMON_HEADERS} DESTINATION include/occ/common)
install(TARGETS occ_common occ_lcmtypes EXPORT occTargets ARCHIVE DESTINATION lib)
install(EXPORT occTargets NAMESPACE occ:: DESTINATION lib/cmake/occ)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/occConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/occConfig.cmake
                              INSTALL_DESTINATION lib/cmake/occ)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/occConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/occConfig.cmake ${PROJECT_BINARY_DIR}/occConfigVersion.cmake
        DESTINATION lib/cmake/occ)
