# GoogleTest unit tests of cairn_fem, with a main that starts MPI (and PETSc).
add_executable(test_fem test_main.cc test_elastic_far_field.cc test_far_field_repeat.cc)
DEAL_II_SETUP_TARGET(test_fem)
target_link_libraries(test_fem cairn_fem GTest::gtest)

add_test(NAME fem.np1 COMMAND test_fem)
add_test(NAME fem.np2
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe
          ${MPIEXEC_PREFLAGS} $<TARGET_FILE:test_fem> ${MPIEXEC_POSTFLAGS})
set_tests_properties(fem.np1 fem.np2 PROPERTIES
  LABELS "fem;unit" TIMEOUT 300
  ENVIRONMENT "${CAIRN_MPI_ENV}")

# The Kirsch verification case through the real executable (1 and 2 ranks),
# its summary.json checked by check_kirsch.cmake.
if(TARGET cairn)
  set(_case ${CMAKE_SOURCE_DIR}/cases/verification/kirsch.prm)
  foreach(_np 1 2)
    set(_out ${CMAKE_CURRENT_BINARY_DIR}/kirsch_np${_np})
    add_test(NAME fem.kirsch_case.np${_np}.run
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_np} --oversubscribe
              ${MPIEXEC_PREFLAGS} $<TARGET_FILE:cairn> ${_case} --output ${_out}
              --set "Output/write vtu=false" --set "Verification/re-solves=0"
              ${MPIEXEC_POSTFLAGS})
    add_test(NAME fem.kirsch_case.np${_np}.check
      COMMAND ${CMAKE_COMMAND} -DSUMMARY=${_out}/summary.json
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_kirsch.cmake)
    set_tests_properties(fem.kirsch_case.np${_np}.run PROPERTIES
      FIXTURES_SETUP kirsch_np${_np} LABELS "fem;regression" TIMEOUT 600
      ENVIRONMENT "${CAIRN_MPI_ENV}")
    set_tests_properties(fem.kirsch_case.np${_np}.check PROPERTIES
      FIXTURES_REQUIRED kirsch_np${_np} LABELS "fem;regression")
  endforeach()
endif()
