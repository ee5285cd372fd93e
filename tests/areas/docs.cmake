# Documentation checks. Included from the end of tests/CMakeLists.txt.
# No tracked text file dates a result by a numbered round of work or cites an issue by number
# (tests/regression/check_no_history.py prints file:line for each). Exact: any such line fails;
# exit 77 (not a git work tree, e.g. a source tarball) is a skip.
add_test(NAME docs.no_history
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_no_history.py
          ${CMAKE_SOURCE_DIR})
set_tests_properties(docs.no_history PROPERTIES SKIP_RETURN_CODE 77)
