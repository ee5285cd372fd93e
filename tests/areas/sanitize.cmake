# Sanitizers in the suite, bounded: the engine built with AddressSanitizer and
# UndefinedBehaviorSanitizer (cairn_dem_sanitized, -O1 -g; dem/CMakeLists.txt) under the unit
# tests and under a handful of short cases run by build/cairn_sanitized: a collision, a bonded
# lattice, a small lab test (the lab_specimen test's specimen), a small coupled tunnel on 2
# ranks. Any sanitizer report fails its test (halt_on_error, abort_on_error, and the report's
# first line matched; leaks are not checked: Open MPI and PETSc keep their allocations to the
# end by design, tests/asan.supp). The whole suite under the sanitizers, everything
# instrumented, for long runs: tests/sanitize.sh.
if(TARGET cairn_sanitized)
  set(_san_env "${CAIRN_MPI_ENV};ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=1:detect_stack_use_after_return=0:strict_string_checks=1:check_initialization_order=1;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
  set(_san_fail "ERROR: AddressSanitizer|runtime error:|ERROR: LeakSanitizer")
  add_test(NAME sanitize.unit_tests COMMAND cairn_unit_tests_sanitized)
  set_tests_properties(sanitize.unit_tests PROPERTIES ENVIRONMENT "${_san_env}" LABELS sanitize
    FAIL_REGULAR_EXPRESSION "${_san_fail}")
  # cairn_san_case(NAME NP <n> ARGS ...): build/cairn_sanitized on the arguments, n ranks.
  function(cairn_san_case name)
    cmake_parse_arguments(S "" "NP" "ARGS" ${ARGN})
    if(NOT S_NP)
      set(S_NP 1)
    endif()
    add_test(NAME sanitize.${name}
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${S_NP} ${MPIEXEC_PREFLAGS}
              $<TARGET_FILE:cairn_sanitized> ${S_ARGS}
              --output ${CMAKE_CURRENT_BINARY_DIR}/runs/sanitize_${name})
    set_tests_properties(sanitize.${name} PROPERTIES ENVIRONMENT "${_san_env}"
      PROCESSORS ${S_NP} TIMEOUT 900 LABELS sanitize FAIL_REGULAR_EXPRESSION "${_san_fail}")
  endfunction()
  cairn_san_case(collision ARGS ${_c})
  cairn_san_case(bonded_lattice ARGS ${CMAKE_SOURCE_DIR}/cases/verification/bonded_lattice.prm
                 --set "Lattice/columns=20" --set "Lattice/rows=20")
  cairn_san_case(lab_uniaxial ARGS ${_lab} --set "Specimen/load from=${_spec}"
                 --set "Test/post-peak fraction=0.9")
  set_property(TEST sanitize.lab_uniaxial APPEND PROPERTY FIXTURES_REQUIRED lab_specimen)
  # The coupled tunnel cut short: a 4 m cell, a 15 m zone, one stage of at most 3000 steps.
  cairn_san_case(tunnel_2ranks NP 2 ARGS ${_tunnel_prm} --set "Tunnel/zone radius=15"
                 --set "Tunnel/stages=1" --set "Tunnel/far field width=100"
                 --set "Specimen/floaters=remove" --set "Specimen/cell size=4"
                 --set "Tunnel/maximum stage steps=3000")
  set_tests_properties(sanitize.tunnel_2ranks PROPERTIES TIMEOUT 1500)
endif()
