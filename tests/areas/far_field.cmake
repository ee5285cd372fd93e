# The elastic far field on its own (tests/fem: unit tests on 1 and 2 ranks, the Kirsch
# solution and its convergence), and its guard.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fem/CMakeLists.txt)
  add_subdirectory(fem)
endif()
