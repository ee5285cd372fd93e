// cairn: coupled continuum / bonded-particle simulation of rock around tunnels.
// main() only starts MPI (and PETSc, through deal.II) and hands over to the driver.
#include <deal.II/base/mpi.h>

#include "driver.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return cairn::run_driver(argc, argv, MPI_COMM_WORLD);
}
