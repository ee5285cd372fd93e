#include "canonical_direct_solver.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/timer.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <petscvec.h>

#include <algorithm>
#include <numeric>
#include <type_traits>

namespace cairn::fem
{
  using namespace dealii;

  namespace
  {
    /// Rank 0: every rank's `local`, concatenated in rank order. Collective.
    template <typename T>
    std::vector<T>
    gather_to_root(const std::vector<T> &local, MPI_Comm comm)
    {
      static_assert(std::is_trivially_copyable_v<T>);
      int rank = 0, size = 1;
      MPI_Comm_rank(comm, &rank);
      MPI_Comm_size(comm, &size);
      const long long        bytes = static_cast<long long>(local.size() * sizeof(T));
      std::vector<long long> all(rank == 0 ? size : 0);
      MPI_Gather(&bytes, 1, MPI_LONG_LONG, all.data(), 1, MPI_LONG_LONG, 0, comm);
      std::vector<int> counts(size), displs(size);
      long long        total = 0;
      for (int r = 0; rank == 0 && r < size; ++r)
        {
          AssertThrow(total + all[r] < (1ll << 31),
                      ExcMessage("far field: more than 2 GB to gather for the direct solve"));
          counts[r] = static_cast<int>(all[r]);
          displs[r] = static_cast<int>(total);
          total += all[r];
        }
      std::vector<T> out(rank == 0 ? total / sizeof(T) : 0);
      MPI_Gatherv(local.data(),
                  static_cast<int>(bytes),
                  MPI_BYTE,
                  out.data(),
                  counts.data(),
                  displs.data(),
                  MPI_BYTE,
                  0,
                  comm);
      return out;
    }

    /// Every rank agrees on rank 0's flag. Collective.
    bool
    root_says(bool ok, MPI_Comm comm)
    {
      int v = ok ? 1 : 0;
      MPI_Bcast(&v, 1, MPI_INT, 0, comm);
      return v == 1;
    }
  } // namespace

  CanonicalDirectSolver::CanonicalDirectSolver(MPI_Comm comm)
    : comm_(comm)
  {
    MPI_Comm_rank(comm_, &rank_);
  }

  void
  CanonicalDirectSolver::reinit(const std::vector<CellKey>   &cells,
                                const std::vector<size_type> &cell_dofs,
                                const unsigned int            dofs_per_cell,
                                const size_type               n_dofs,
                                const IndexSet               &owned,
                                const std::vector<size_type> &constrained)
  {
    n_       = n_dofs;
    n_owned_ = owned.n_elements();
    AssertThrow(owned.is_contiguous(),
                ExcMessage("CanonicalDirectSolver: owned indices must be contiguous"));
    const std::array<long long, 2> range = {
      {static_cast<long long>(n_owned_ > 0 ? owned.nth_index_in_set(0) : 0),
       static_cast<long long>(n_owned_)}};
    const auto ranges = gather_to_root(std::vector<std::array<long long, 2>>{range}, comm_);
    counts_.clear();
    offsets_.clear();
    long long next = 0;
    for (const auto &r : ranges)
      {
        AssertThrow(r[1] == 0 || r[0] == next,
                    ExcMessage("CanonicalDirectSolver: owned ranges must be in rank order"));
        offsets_.push_back(static_cast<int>(next));
        counts_.push_back(static_cast<int>(r[1]));
        next += r[1];
      }
    AssertThrow(rank_ != 0 || next == static_cast<long long>(n_),
                ExcMessage("CanonicalDirectSolver: the owned ranges do not cover the dofs"));

    // Renumbering by the first cell, in CellId order, that holds an unknown: the cells'
    // order and their local dof order do not depend on the partition.
    const auto all_cells = gather_to_root(cells, comm_);
    const auto all_dofs  = gather_to_root(cell_dofs, comm_);
    const auto all_fixed = gather_to_root(constrained, comm_);
    canonical_.clear();
    constrained_.clear();
    if (rank_ != 0)
      return;
    std::vector<std::size_t> order(all_cells.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return all_cells[a] < all_cells[b];
    });
    const size_type invalid = numbers::invalid_dof_index;
    canonical_.assign(n_, invalid);
    size_type k = 0;
    for (const std::size_t c : order)
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
        {
          const size_type g = all_dofs[c * dofs_per_cell + i];
          if (canonical_[g] == invalid)
            canonical_[g] = k++;
        }
    AssertThrow(k == n_, ExcMessage("CanonicalDirectSolver: a dof lies on no cell"));
    constrained_.assign(n_, false);
    for (const size_type g : all_fixed)
      constrained_[canonical_[g]] = true;
  }

  bool
  CanonicalDirectSolver::factorize(const std::vector<MatrixEntry> &contributions)
  {
    Timer clock;
    auto  all = gather_to_root(contributions, comm_);
    bool  ok  = true;
    if (rank_ == 0)
      {
        for (auto &e : all)
          {
            e.row = canonical_[e.row];
            e.col = canonical_[e.col];
          }
        // Each entry: its contributions summed in increasing order of value.
        std::sort(all.begin(), all.end(), [](const MatrixEntry &a, const MatrixEntry &b) {
          return a.row != b.row ? a.row < b.row :
                 a.col != b.col ? a.col < b.col :
                                  a.value < b.value;
        });
        std::vector<MatrixEntry> summed;
        for (const auto &e : all)
          {
            if (constrained_[e.row] || constrained_[e.col])
              continue;
            if (!summed.empty() && summed.back().row == e.row && summed.back().col == e.col)
              summed.back().value += e.value;
            else
              summed.push_back(e);
          }
        for (size_type i = 0; i < n_; ++i)
          if (constrained_[i])
            summed.push_back({i, i, 1.});
        std::sort(summed.begin(), summed.end(), [](const MatrixEntry &a, const MatrixEntry &b) {
          return a.row != b.row ? a.row < b.row : a.col < b.col;
        });
        DynamicSparsityPattern dsp(n_, n_);
        for (const auto &e : summed)
          dsp.add(e.row, e.col);
        SparsityPattern sp;
        sp.copy_from(dsp);
        matrix_ = std::make_unique<PETScWrappers::SparseMatrix>(sp);
        for (const auto &e : summed)
          matrix_->set(e.row, e.col, e.value);
        matrix_->compress(VectorOperation::insert);

        mumps_ = std::make_unique<PETScWrappers::SparseDirectMUMPS>(control_, MPI_COMM_SELF);
        mumps_->set_symmetric_mode(true);
        // The factorization happens at the first solve and is kept for all later ones.
        PETScWrappers::MPI::Vector b(MPI_COMM_SELF, n_, n_), x(MPI_COMM_SELF, n_, n_);
        b = 1.;
        try
          {
            mumps_->solve(*matrix_, x, b);
          }
        catch (const std::exception &)
          {
            ok = false;
          }
      }
    factorization_seconds_ = clock.wall_time();
    return root_says(ok, comm_);
  }

  std::vector<double>
  CanonicalDirectSolver::sum(const std::vector<VectorEntry> &contributions) const
  {
    auto                all = gather_to_root(contributions, comm_);
    std::vector<double> global;
    if (rank_ == 0)
      {
        std::sort(all.begin(), all.end(), [](const VectorEntry &a, const VectorEntry &b) {
          return a.row != b.row ? a.row < b.row : a.value < b.value;
        });
        global.assign(n_, 0.);
        std::vector<bool> touched(n_, false);
        for (const auto &e : all)
          {
            // The first contribution as it is (not 0 + v: that would turn -0 into +0).
            global[e.row]  = touched[e.row] ? global[e.row] + e.value : e.value;
            touched[e.row] = true;
          }
      }
    return scatter(global);
  }

  bool
  CanonicalDirectSolver::solve(const std::vector<double> &b, std::vector<double> &x)
  {
    const std::vector<double> bg = gather(b);
    std::vector<double>       xg;
    bool                      ok = true;
    if (rank_ == 0)
      {
        PETScWrappers::MPI::Vector bc(MPI_COMM_SELF, n_, n_), xc(MPI_COMM_SELF, n_, n_);
        PetscScalar               *a;
        VecGetArray(bc, &a);
        for (size_type g = 0; g < n_; ++g)
          a[canonical_[g]] = constrained_[canonical_[g]] ? 0. : bg[g];
        VecRestoreArray(bc, &a);
        try
          {
            mumps_->solve(*matrix_, xc, bc);
          }
        catch (const std::exception &)
          {
            ok = false;
          }
        xg.resize(n_);
        const PetscScalar *s;
        VecGetArrayRead(xc, &s);
        for (size_type g = 0; g < n_; ++g)
          xg[g] = s[canonical_[g]];
        VecRestoreArrayRead(xc, &s);
      }
    x = scatter(xg);
    return root_says(ok, comm_);
  }

  std::vector<double>
  CanonicalDirectSolver::gather(const std::vector<double> &owned) const
  {
    AssertThrow(owned.size() == n_owned_, ExcMessage("CanonicalDirectSolver: wrong size"));
    std::vector<double> global(rank_ == 0 ? n_ : 0);
    MPI_Gatherv(owned.data(),
                static_cast<int>(owned.size()),
                MPI_DOUBLE,
                global.data(),
                counts_.data(),
                offsets_.data(),
                MPI_DOUBLE,
                0,
                comm_);
    return global;
  }

  std::vector<double>
  CanonicalDirectSolver::scatter(const std::vector<double> &global) const
  {
    std::vector<double> owned(n_owned_);
    MPI_Scatterv(global.data(),
                 counts_.data(),
                 offsets_.data(),
                 MPI_DOUBLE,
                 owned.data(),
                 static_cast<int>(owned.size()),
                 MPI_DOUBLE,
                 0,
                 comm_);
    return owned;
  }
} // namespace cairn::fem
