# OCC: control stack for magnetic-wheel climbing robots.
# Configure through ./occ or the presets in CMakePresets.json.
cmake_minimum_required(VERSION 3.25)
project(occ VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OCC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OCC_BUILD_TESTS "Build the tests" ON)

# LCM comes from the pinned PyPI wheel inside the checkout's venv (docs/DESIGN.md §4).
# Debian's liblcm has the same SONAME and a cross-talk bug: never link it.
set(OCC_VENV "${CMAKE_CURRENT_SOURCE_DIR}/.venv" CACHE PATH "Python venv holding lcm==1.5.3")
file(GLOB OCC_LCM_PREFIX "${OCC_VENV}/lib/python3*/site-packages")
if(NOT OCC_LCM_PREFIX)
  message(FATAL_ERROR "No venv at ${OCC_VENV}: run ./occ setup first")
endif()
list(GET OCC_LCM_PREFIX 0 OCC_LCM_PREFIX)
list(PREPEND CMAKE_PREFIX_PATH "${OCC_LCM_PREFIX}")
find_package(lcm 1.5.3 EXACT CONFIG REQUIRED)
include(${LCM_USE_FILE})
set(OCC_LCM_LIBDIR "${OCC_LCM_PREFIX}/lib")

# Every binary resolves liblcm.so.1 to the venv's copy in the build tree, and to the copy
# installed next to it (P/lib, cmake/install.cmake) once installed: no path into the checkout.
set(CMAKE_BUILD_RPATH "${OCC_LCM_LIBDIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib")
set(CMAKE_BUILD_RPATH_USE_ORIGIN OFF)
# DT_RPATH (not RUNPATH) so that LD_LIBRARY_PATH cannot swap in another liblcm.
add_link_options(-Wl,--disable-new-dtags)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # JSON files: run.json, measures, bench.json
find_package(Threads REQUIRED)

# The message types' jar for lcm-spy, where a JDK is there (not one of the set-up packages).
find_package(Java 11 COMPONENTS Development)
if(Java_FOUND)
  include(UseJava)
  set(OCC_HAVE_JAVA ON)
endif()

include(cmake/occ.cmake)

add_subdirectory(lcmtypes)
add_subdirectory(src)
add_subdirectory(sim)
add_subdirectory(calib)
include(cmake/install.cmake)
if(OCC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(test)
endif()
