#pragma once

#include <deal.II/base/index_set.h>
#include <deal.II/base/types.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/solver_control.h>

#include <mpi.h>

#include <array>
#include <memory>
#include <vector>

namespace cairn::fem
{
  /**
   * @brief A direct solve whose bits depend neither on the number of ranks nor on timing.
   *
   * MUMPS factorizing across several ranks adds the contributions of the other ranks' fronts
   * in the order in which its messages arrive, so two solves of the same matrix and
   * right-hand side differ in their last bits; and a matrix or vector assembled across ranks
   * sums the contributions of each entry in an order that depends on the partition. Here:
   *
   * - every contribution (a cell's, a point spring's, a point force's) is sent to rank 0 as
   *   it is, and each entry is the sum of its contributions taken in increasing order of
   *   their values: the same multiset gives the same sum whoever computed which part;
   * - the unknowns are renumbered by the first cell (in `CellId` order) that holds them, so
   *   the matrix, and the fill-reducing ordering MUMPS computes from it, are the same on any
   *   rank count;
   * - rank 0 factorizes (MUMPS Cholesky on one process, deterministic) and solves; each rank
   *   receives its owned part of the solution.
   *
   * Owned index ranges must be contiguous and in rank order (deal.II's numbering on a
   * distributed triangulation). Only homogeneous constraints x_i = 0 are supported: their
   * rows carry a unit diagonal.
   */
  class CanonicalDirectSolver
  {
  public:
    using size_type = dealii::types::global_dof_index;
    using CellKey   = std::array<unsigned int, 4>; ///< `CellId::to_binary<dim>()`
    struct MatrixEntry
    {
      size_type row, col;
      double    value;
    };
    struct VectorEntry
    {
      size_type row;
      double    value;
    };

    explicit CanonicalDirectSolver(MPI_Comm comm);

    /**
     * @brief The canonical numbering. Collective; each rank passes its owned cells' keys,
     * their dof indices (`dofs_per_cell` per cell, in the cells' order), its owned indices
     * and the constrained indices it knows of (duplicates across ranks allowed).
     */
    void
    reinit(const std::vector<CellKey>   &cells,
           const std::vector<size_type> &cell_dofs,
           unsigned int                  dofs_per_cell,
           size_type                     n_dofs,
           const dealii::IndexSet       &owned,
           const std::vector<size_type> &constrained);

    /// Sums the matrix contributions (canonically, on rank 0) and factorizes. Collective.
    /// Returns false on every rank if the factorization failed.
    bool
    factorize(const std::vector<MatrixEntry> &contributions);

    /// The canonical sum of vector contributions, this rank's owned part (dense, in owned
    /// order). Collective.
    std::vector<double>
    sum(const std::vector<VectorEntry> &contributions) const;

    /// x = A^-1 b, both this rank's owned part. Collective; false on every rank if the
    /// solve failed.
    bool
    solve(const std::vector<double> &b, std::vector<double> &x);

    double
    factorization_seconds() const
    {
      return factorization_seconds_;
    }

  private:
    /// Rank 0: the global vector in deal.II's numbering from every rank's owned part.
    std::vector<double>
    gather(const std::vector<double> &owned) const;
    /// Every rank's owned part of a global vector held by rank 0.
    std::vector<double>
    scatter(const std::vector<double> &global) const;

    MPI_Comm               comm_;
    int                    rank_    = 0;
    size_type              n_       = 0;
    size_type              n_owned_ = 0;
    std::vector<int>       counts_, offsets_; ///< rank 0: owned sizes and first indices
    std::vector<size_type> canonical_;        ///< rank 0: deal.II index -> canonical index
    std::vector<bool>      constrained_;      ///< rank 0, canonical numbering

    dealii::SolverControl                                     control_;
    std::unique_ptr<dealii::PETScWrappers::SparseMatrix>      matrix_; ///< rank 0
    std::unique_ptr<dealii::PETScWrappers::SparseDirectMUMPS> mumps_;  ///< rank 0
    double                                                    factorization_seconds_ = 0;
  };
} // namespace cairn::fem
