// Reproducer: a tunnel-like far field (band, point springs, no corner pins, direct solve)
// built and solved several times in one process; prints a hash of the unit rhs, of the rhs
// with point forces, of the solution and of the stress at band points for every round.
#include <deal.II/base/mpi.h>

#include "fem/elastic_far_field.h"

#include <petscvec.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

using namespace dealii;
namespace fem = cairn::fem;

namespace
{
  std::uint64_t fnv(const void *p, std::size_t n, std::uint64_t h = 1469598103934665603ull)
  {
    const unsigned char *c = static_cast<const unsigned char *>(p);
    for (std::size_t i = 0; i < n; ++i)
      h = (h ^ c[i]) * 1099511628211ull;
    return h;
  }

  std::uint64_t hash(const fem::LA::MPI::Vector &v)
  {
    const PetscScalar *a;
    PetscInt           n;
    VecGetLocalSize(v, &n);
    VecGetArrayRead(v, &a);
    std::uint64_t h = fnv(a, n * sizeof(PetscScalar));
    VecRestoreArrayRead(v, &a);
    const auto all = Utilities::MPI::gather(MPI_COMM_WORLD, h, 0);
    std::uint64_t g = 0;
    for (auto x : all)
      g = fnv(&x, sizeof x, g);
    return g;
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const unsigned int rank   = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  const unsigned int nranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const int          rounds = argc > 1 ? std::atoi(argv[1]) : 5;
  const bool         cg     = argc > 2 && std::string(argv[2]) == "cg";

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
  fp.solver_method     = cg ? fem::SolverMethod::cg_amg : fem::SolverMethod::direct;
  fp.pin_corners       = false;
  fp.write_csv         = false;
  fp.write_vtu         = false;

  // Band points: split over the ranks as balls would be.
  std::vector<Point<2>>       pts;
  std::vector<double>         k;
  std::vector<Tensor<1, 2>>   f;
  const unsigned int          n = 4000;
  for (unsigned int i = 0; i < n; ++i)
    {
      if (i % nranks != rank)
        continue;
      const double th = 2 * M_PI * (0.618034 * i - std::floor(0.618034 * i));
      const double r  = 15.05 + 2.9 * ((i * 37) % 101) / 101.;
      pts.emplace_back(r * std::cos(th), r * std::sin(th));
      k.push_back(2e10);
      Tensor<1, 2> t;
      t[0] = 1e4 * std::sin(3 * th + i);
      t[1] = 1e4 * std::cos(5 * th - i);
      f.push_back(t);
    }

  std::ostringstream null;
  for (int round = 0; round < rounds; ++round)
    {
      fem::ElasticFarField<2> fe(MPI_COMM_WORLD, fp, null);
      fe.set_point_springs(pts, k);
      fe.setup();
      fe.assemble();
      const std::uint64_t h_unit = hash(fe.unit_rhs());
      fem::LA::MPI::Vector rhs(fe.unit_rhs());
      fe.add_point_forces(pts, f, rhs);
      const std::uint64_t h_rhs = hash(rhs);
      fem::LA::MPI::Vector x = fe.make_rhs();
      fe.solve(rhs, x);
      const std::uint64_t h_x = hash(x);
      fe.set_solution(x);
      const auto s = fe.evaluate_stress(pts);
      const auto u = fe.evaluate_displacement(pts);
      std::uint64_t hs = fnv(s.data(), s.size() * sizeof(s[0]));
      hs = fnv(u.data(), u.size() * sizeof(u[0]), hs);
      const auto    all = Utilities::MPI::gather(MPI_COMM_WORLD, hs, 0);
      std::uint64_t g   = 0;
      for (auto v : all)
        g = fnv(&v, sizeof v, g);
      const double xn = x.l2_norm();
      if (rank == 0 && std::getenv("FFR_DUMP"))
        for (const char *w : {"A", "b", "x"})
          {
            const std::string from = std::string("/tmp/ffr_") + w + ".bin";
            std::filesystem::copy_file(from, from + "." + std::to_string(round),
                                       std::filesystem::copy_options::overwrite_existing);
          }
      if (rank == 0)
        std::printf("round %d unit_rhs %016llx rhs %016llx x %016llx eval %016llx "
                    "x.l2 %.17g\n",
                    round, (unsigned long long)h_unit, (unsigned long long)h_rhs,
                    (unsigned long long)h_x, (unsigned long long)g, xn);
    }
}
