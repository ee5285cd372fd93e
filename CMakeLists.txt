cmake_minimum_required(VERSION 3.16)

# Release by default: the DEM hot loops are 10-50x slower without optimisation.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

project(cairn LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(CAIRN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CAIRN_LONG_TESTS "Also register the ctests that take minutes each (the tunnel's creep hold)" OFF)

# ---------------------------------------------------------------- dependencies
find_package(deal.II 9.4 QUIET
  HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)
if(NOT deal.II_FOUND)
  message(FATAL_ERROR
    "cairn needs deal.II >= 9.4 (Debian 12: apt-get install libdeal.ii-dev). "
    "Run ./setup.sh or pass -DDEAL_II_DIR=<path to deal.IIConfig.cmake>.")
endif()
foreach(_feature MPI P4EST PETSC)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR
      "deal.II at ${DEAL_II_PATH} was built without ${_feature}; cairn needs "
      "deal.II with MPI, p4est and PETSc (Debian's libdeal.ii-dev has all three).")
  endif()
endforeach()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(GTest REQUIRED)

# Warnings for our own targets (deal.II targets get deal.II's flags as well).
add_library(cairn_warnings INTERFACE)
target_compile_options(cairn_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local)
if(CAIRN_SANITIZE)
  target_compile_options(cairn_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(cairn_warnings INTERFACE -fsanitize=address,undefined)
endif()

# The git revision, recorded in every summary.json; refreshed at every build.
add_custom_target(cairn_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/generated/cairn/revision.h
          -P ${CMAKE_SOURCE_DIR}/cases/driver/revision.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/cairn/revision.h
  COMMENT "Recording git revision")

enable_testing()

add_subdirectory(dem)
if(EXISTS ${CMAKE_SOURCE_DIR}/fem/CMakeLists.txt)
  add_subdirectory(fem)
endif()
add_subdirectory(coupling)
add_subdirectory(cases)
add_subdirectory(tests)
