#pragma once

#include <deal.II/base/exceptions.h>
#include <deal.II/lac/petsc_vector.h>

#include <petscvec.h>

#include <cstddef>
#include <vector>

namespace cairn::fem
{
  /// This rank's owned entries of a non-ghosted PETSc vector, in its local order.
  inline std::vector<double>
  owned_values(const dealii::PETScWrappers::MPI::Vector &v)
  {
    const PetscScalar *a;
    PetscInt           n;
    VecGetLocalSize(v, &n);
    VecGetArrayRead(v, &a);
    std::vector<double> out(a, a + n);
    VecRestoreArrayRead(v, &a);
    return out;
  }

  /// v_i = w_i (or v_i += w_i with `add`) over this rank's owned entries of a non-ghosted
  /// PETSc vector; w has one value per owned entry.
  inline void
  set_owned_values(dealii::PETScWrappers::MPI::Vector &v,
                   const std::vector<double>          &w,
                   const bool                          add)
  {
    PetscScalar *a;
    PetscInt     n;
    VecGetLocalSize(v, &n);
    AssertThrow(static_cast<std::size_t>(n) == w.size(), dealii::ExcInternalError());
    VecGetArray(v, &a);
    for (PetscInt i = 0; i < n; ++i)
      a[i] = add ? a[i] + w[i] : w[i];
    VecRestoreArray(v, &a);
  }
} // namespace cairn::fem
