#pragma once

#include <mpi.h>

namespace cairn
{
  /**
   * @brief The `cairn` command line: `cairn CASE.prm [--set "a/b/name=value"]... [--output DIR]`,
   * `cairn --help`, `cairn --print-parameters [CASE.prm | --scene NAME]`, `cairn --list-scenes`.
   *
   * Returns the process exit code: 0 on success, 2 for bad input (one line on stderr naming the
   * parameter), 1 for a failure during the run.
   */
  int
  run_driver(int argc, char **argv, MPI_Comm comm);
} // namespace cairn
