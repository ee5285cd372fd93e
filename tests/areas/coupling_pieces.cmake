# The coupling's unit tests (GoogleTest, tests/coupling/): the pieces of a coupled excavation
# (in-situ installation, pre-analysis, excavation supports, wall measures, depth of failure)
# against hand-worked values and closed forms, each tolerance argued in its file; on 1 and 2
# ranks (the measures gather on rank 0 and broadcast, the supports are gathered on every rank).
if(TARGET cairn_fem)
  file(GLOB CAIRN_COUPLING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/coupling/*.cc)
  # The GoogleTest main that starts MPI is the fem tests' (tests/fem/test_main.cc).
  add_executable(test_coupling ${CAIRN_COUPLING_TESTS} ${CMAKE_CURRENT_SOURCE_DIR}/fem/test_main.cc)
  DEAL_II_SETUP_TARGET(test_coupling)
  target_link_libraries(test_coupling cairn_coupling GTest::gtest)
  add_test(NAME coupling.unit.np1 COMMAND test_coupling)
  add_test(NAME coupling.unit.np2
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe
            ${MPIEXEC_PREFLAGS} $<TARGET_FILE:test_coupling> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(coupling.unit.np1 coupling.unit.np2 PROPERTIES
    LABELS "coupling;unit" TIMEOUT 300
    ENVIRONMENT "${CAIRN_MPI_ENV}")
  set_tests_properties(coupling.unit.np2 PROPERTIES PROCESSORS 2)
endif()
