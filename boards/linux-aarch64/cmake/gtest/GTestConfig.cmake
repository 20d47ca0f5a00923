# GoogleTest for the linux-aarch64 build, compiled by the cross compiler from the sources of
# Debian's googletest package (/usr/src/googletest), with the imported names of FindGTest.
# SYSTEM (CMake 3.25): its headers are system headers for our strict-warning targets.
if(NOT TARGET GTest::gtest)
  set(WINDHOVER_GOOGLETEST_SOURCE /usr/src/googletest CACHE PATH "GoogleTest sources")
  if(NOT EXISTS ${WINDHOVER_GOOGLETEST_SOURCE}/CMakeLists.txt)
    message(FATAL_ERROR "GoogleTest sources not found in ${WINDHOVER_GOOGLETEST_SOURCE} (apt-get install googletest)")
  endif()
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK ON CACHE BOOL "" FORCE)
  add_subdirectory(${WINDHOVER_GOOGLETEST_SOURCE} ${CMAKE_BINARY_DIR}/_googletest EXCLUDE_FROM_ALL SYSTEM)
  foreach(name gtest gtest_main gmock gmock_main)
    if(NOT TARGET GTest::${name})  # GoogleTest 1.11+ defines these aliases itself
      add_library(GTest::${name} ALIAS ${name})
    endif()
  endforeach()
endif()
set(GTest_FOUND TRUE)
set(GTest_VERSION 1.12.1)
