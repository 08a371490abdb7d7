# Tests in three tiers (docs/STYLE.md 9): unit tests per class, in-process LCM tests on
# memq://, and tests that run real binaries in a private network namespace through
# test/netns_run.sh. Each component keeps its tests in test/<component>/.
set(OCC_NETNS_RUN ${CMAKE_CURRENT_SOURCE_DIR}/netns_run.sh)

file(GLOB OCC_TEST_SUBDIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${OCC_TEST_SUBDIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
