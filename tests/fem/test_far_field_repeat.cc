// The far field's direct solve gives the same bits when the same problem is built and solved
// again on the same ranks, and the same bits on 1 and on 2 ranks (fem.np1, fem.np2). The
// reference is the first round's own result, and the problem solved alone on each rank
// (MPI_COMM_SELF): the property under test is that nothing in setup, assembly,
// factorization, solve or evaluation depends on timing (message arrival order, load) or on
// the partition. Tolerance: none (bitwise).
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

#include "fem/elastic_far_field.h"
#include "fem/owned_values.h"

using namespace dealii;
namespace fem = cairn::fem;
using fem::owned_values;

namespace
{
  template <typename T>
  bool
  same_bits(const std::vector<T> &x, const std::vector<T> &y)
  {
    return x.size() == y.size() &&
           (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(T)) == 0);
  }

  /// The coupling's far field (REFERENCE.md 6): a band from 15 m to 18 m in a 260 m box, no
  /// corner pins, the direct solver.
  fem::ElasticFarFieldParameters
  band_far_field()
  {
    fem::ElasticFarFieldParameters fp;
    fp.hole_radius       = 15;
    fp.band_outer        = 18;
    fp.box_width         = 260;
    fp.box_height        = 260;
    fp.youngs_modulus    = 9e9;
    fp.poisson_ratio     = 0.22;
    fp.sigma1            = 10.64e6;
    fp.sigma3            = 5.32e6;
    fp.cells_around_hole = 48;
    fp.solver_method     = fem::SolverMethod::direct;
    fp.pin_corners       = false;
    fp.write_csv         = false;
    fp.write_vtu         = false;
    return fp;
  }

  /// 4000 points in the band with springs and two sets of forces; point i goes to rank
  /// i % nranks (as balls are split over the ranks).
  void
  band_problem(const unsigned int         rank,
               const unsigned int         nranks,
               std::vector<Point<2>>     &points,
               std::vector<double>       &k,
               std::vector<Tensor<1, 2>> &f1,
               std::vector<Tensor<1, 2>> &f2)
  {
    for (unsigned int i = 0; i < 4000; ++i)
      if (i % nranks == rank)
        {
          const double th = 2 * M_PI * (0.618034 * i - std::floor(0.618034 * i));
          const double r  = 15.05 + 2.9 * ((i * 37) % 101) / 101.;
          points.emplace_back(r * std::cos(th), r * std::sin(th));
          k.push_back(2e10);
          Tensor<1, 2> t;
          t[0] = 1e4 * std::sin(3 * th + i);
          t[1] = 1e4 * std::cos(5 * th - i);
          f1.push_back(t);
          f2.push_back(-0.5 * t);
        }
  }

  struct Round
  {
    std::vector<double>                unit_rhs, rhs, x1, x2;
    std::vector<SymmetricTensor<2, 2>> stress;
    std::vector<Tensor<1, 2>>          displacement;
  };
} // namespace

// The coupling's far field (REFERENCE.md 6): a band from 15 m to 18 m in a 260 m box, no
// corner pins, 4000 point springs in the band split over the ranks as the balls are, point
// forces on the springs' points, the direct solver. Built, factorized and solved 8 times,
// each time with two right-hand sides (the kept factorization's re-solve path), then the
// stress and the displacement evaluated at the points. Every round must give the first
// round's bits in the unit rhs, the rhs with point forces, both solutions and both
// evaluations. With MUMPS factorizing across the 2 ranks (the other rank's contributions to a
// front added in the order in which they arrive) this test failed in each of 3 tries on 2
// ranks (the solution differed from round 0 in 1 to 6 of the 7 rounds; the matrix and the
// rhs, dumped by PETSc, were the same bit for bit).
TEST(ElasticFarField, DirectSolveIsBitwiseRepeatable)
{
  const unsigned int rank   = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  const unsigned int nranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);

  const fem::ElasticFarFieldParameters fp = band_far_field();

  std::vector<Point<2>>     points;
  std::vector<double>       k;
  std::vector<Tensor<1, 2>> f1, f2;
  band_problem(rank, nranks, points, k, f1, f2);

  std::vector<Round> rounds;
  std::ostringstream quiet;
  for (unsigned int round = 0; round < 8; ++round)
    {
      fem::ElasticFarField<2> fe(MPI_COMM_WORLD, fp, quiet);
      fe.set_point_springs(points, k);
      fe.setup();
      fe.assemble();
      Round r;
      r.unit_rhs = owned_values(fe.unit_rhs());
      fem::LA::MPI::Vector rhs(fe.unit_rhs()), x = fe.make_rhs();
      fe.add_point_forces(points, f1, rhs);
      r.rhs = owned_values(rhs);
      fe.solve(rhs, x);
      r.x1                      = owned_values(x);
      fem::LA::MPI::Vector rhs2 = fe.make_rhs();
      fe.add_point_forces(points, f2, rhs2);
      fe.solve(rhs2, x);
      r.x2 = owned_values(x);
      fe.set_solution(x);
      r.stress       = fe.evaluate_stress(points);
      r.displacement = fe.evaluate_displacement(points);
      rounds.push_back(std::move(r));
    }
  for (unsigned int round = 1; round < rounds.size(); ++round)
    {
      const Round &a = rounds[0], &b = rounds[round];
      const int    same[6] = {same_bits(a.unit_rhs, b.unit_rhs),
                              same_bits(a.rhs, b.rhs),
                              same_bits(a.x1, b.x1),
                              same_bits(a.x2, b.x2),
                              same_bits(a.stress, b.stress),
                              same_bits(a.displacement, b.displacement)};
      const char  *what[6] = {"unit rhs", "rhs", "solution", "re-solve", "stress", "displacement"};
      for (unsigned int i = 0; i < 6; ++i)
        EXPECT_EQ(Utilities::MPI::min(same[i], MPI_COMM_WORLD), 1)
          << what[i] << " of round " << round << " differs from round 0";
    }
}

// The same problem on one rank and on all of them: the same bits. Each rank solves it alone
// (MPI_COMM_SELF, all the points and forces) and with the other ranks (its share of them);
// the displacement and the stress at its share of the points, after a solve and after a
// re-solve, must agree bit for bit (on 1 rank the two runs are the same program).
TEST(ElasticFarField, DirectSolveIsRankIndependent)
{
  const unsigned int                   rank   = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  const unsigned int                   nranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const fem::ElasticFarFieldParameters fp     = band_far_field();
  std::ostringstream                   quiet;

  const auto run = [&](MPI_Comm                     comm,
                       const unsigned int           r,
                       const unsigned int           n,
                       const std::vector<Point<2>> &at) {
    std::vector<Point<2>>     points;
    std::vector<double>       k;
    std::vector<Tensor<1, 2>> f1, f2;
    band_problem(r, n, points, k, f1, f2);
    fem::ElasticFarField<2> fe(comm, fp, quiet);
    fe.set_point_springs(points, k);
    fe.setup();
    fe.assemble();
    Round                out;
    fem::LA::MPI::Vector rhs(fe.unit_rhs()), x = fe.make_rhs();
    fe.add_point_forces(points, f1, rhs);
    fe.solve(rhs, x);
    fe.set_solution(x);
    out.stress                = fe.evaluate_stress(at);
    out.displacement          = fe.evaluate_displacement(at);
    fem::LA::MPI::Vector rhs2 = fe.make_rhs();
    fe.add_point_forces(points, f2, rhs2);
    fe.solve(rhs2, x);
    fe.set_solution(x);
    const auto s2 = fe.evaluate_stress(at);
    const auto u2 = fe.evaluate_displacement(at);
    out.stress.insert(out.stress.end(), s2.begin(), s2.end());
    out.displacement.insert(out.displacement.end(), u2.begin(), u2.end());
    return out;
  };
  std::vector<Point<2>>     mine;
  std::vector<double>       k;
  std::vector<Tensor<1, 2>> f1, f2;
  band_problem(rank, nranks, mine, k, f1, f2);
  const Round world = run(MPI_COMM_WORLD, rank, nranks, mine);
  const Round self  = run(MPI_COMM_SELF, 0, 1, mine);
  EXPECT_EQ(Utilities::MPI::min(int(same_bits(world.stress, self.stress)), MPI_COMM_WORLD), 1)
    << "stress on " << nranks << " ranks differs from 1 rank";
  EXPECT_EQ(Utilities::MPI::min(int(same_bits(world.displacement, self.displacement)),
                                MPI_COMM_WORLD),
            1)
    << "displacement on " << nranks << " ranks differs from 1 rank";
}
