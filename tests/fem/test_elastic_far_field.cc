// Unit tests of the elastic far field against analytic references. Run on 1
// and on 2 ranks (tests/fem/CMakeLists.txt).
#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "fem/elastic_far_field.h"
#include "fem/kirsch.h"

using namespace dealii;
using cairn::fem::ElasticFarField;
using cairn::fem::ElasticFarFieldParameters;
using cairn::fem::KirschSolution;
using cairn::fem::OuterBoundary;

namespace
{
  constexpr double pi = 3.14159265358979323846;

  unsigned int
  rank()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  }

  /// Deterministic points inside the holed 70 m box (same on every rank).
  std::vector<Point<2>>
  sample_points(const double a, const double half, const unsigned int n)
  {
    std::vector<Point<2>> p;
    for (unsigned int i = 0; i < n; ++i)
      {
        const double th = 2. * pi * (0.618034 * i - std::floor(0.618034 * i));
        const double s  = (i % 7 + 0.5) / 7.;
        // radius from just outside the hole to just inside the box along th
        const double rmax = 0.999 * half / std::max(std::abs(std::cos(th)), std::abs(std::sin(th)));
        const double r    = 1.001 * a + s * (rmax - 1.001 * a);
        p.emplace_back(r * std::cos(th), r * std::sin(th));
      }
    // the crown, the side wall (mesh vertices on the hole) and a corner
    p.emplace_back(0., a);
    p.emplace_back(a, 0.);
    p.emplace_back(half, half);
    return p;
  }

  KirschSolution
  kirsch_of(const ElasticFarFieldParameters &prm)
  {
    return {prm.hole_radius,
            prm.sigma1,
            prm.sigma3,
            prm.sigma1_angle * pi / 180.,
            prm.shear_modulus(),
            prm.poisson_ratio};
  }
} // namespace

// (a) A uniform strain u = G x + c is in the FE space (isoparametric Q1/Q2):
// the evaluation API must return it to round-off at points owned by any rank,
// and the stress must equal sigma_0 + Hooke(eps). Tolerance 1e-10 relative:
// round-off of the inverse mapping (RemotePointEvaluation Newton iteration)
// and of the interpolation, far above 1e-16 and far below any real error.
TEST(ElasticFarField, UniformStrainIsReproducedExactly)
{
  for (const unsigned int degree : {1u, 2u})
    {
      ElasticFarFieldParameters prm;
      prm.degree             = degree;
      prm.cells_around_hole  = 16;
      prm.global_refinements = 1;
      ElasticFarField<2> ff(MPI_COMM_WORLD, prm);
      ff.setup();

      const double                   g00 = 1.e-3, g01 = -4.e-4, g10 = 2.5e-4, g11 = -7.e-4;
      const double                   c0 = 0.02, c1 = -0.01;
      FunctionFromFunctionObjects<2> field(
        {[=](const Point<2> &x) { return c0 + g00 * x[0] + g01 * x[1]; },
         [=](const Point<2> &x) { return c1 + g10 * x[0] + g11 * x[1]; }});
      ff.set_solution(field);

      // Every rank asks for all points, so each rank asks for points that
      // the other rank owns; rank 1 asks in reverse order.
      std::vector<Point<2>> pts = sample_points(prm.hole_radius, 35., 60);
      if (rank() % 2 == 1)
        std::reverse(pts.begin(), pts.end());
      const auto u     = ff.evaluate_displacement(pts);
      const auto sigma = ff.evaluate_stress(pts);
      ASSERT_EQ(u.size(), pts.size());

      const double          lambda = prm.lame_lambda(), mu = prm.shear_modulus();
      SymmetricTensor<2, 2> eps;
      eps[0][0] = g00;
      eps[1][1] = g11;
      eps[0][1] = 0.5 * (g01 + g10);
      const SymmetricTensor<2, 2> sigma_exact =
        prm.in_situ_stress() + lambda * trace(eps) * unit_symmetric_tensor<2>() + 2. * mu * eps;
      double u_scale = 0.;
      for (const auto &p : pts)
        u_scale = std::max(u_scale, Tensor<1, 2>({field.value(p, 0), field.value(p, 1)}).norm());
      for (unsigned int i = 0; i < pts.size(); ++i)
        {
          const Tensor<1, 2> ue({field.value(pts[i], 0), field.value(pts[i], 1)});
          EXPECT_LE((u[i] - ue).norm(), 1e-10 * u_scale) << "Q" << degree << " point " << pts[i];
          EXPECT_LE((sigma[i] - sigma_exact).norm(), 1e-10 * sigma_exact.norm())
            << "Q" << degree << " point " << pts[i];
        }
    }
}

// (a') Point forces: for every FE function v, rhs . V = sum_k F_k . v(p_k).
// With v a linear field (in the FE space) the identity is exact; tolerance
// 1e-10 relative for round-off. Points are away from the pinned corners.
TEST(ElasticFarField, PointForcesAreConsistentWithEvaluation)
{
  ElasticFarFieldParameters prm;
  prm.cells_around_hole  = 16;
  prm.global_refinements = 1;
  ElasticFarField<2> ff(MPI_COMM_WORLD, prm);
  ff.setup();
  std::vector<Point<2>>     pts;
  std::vector<Tensor<1, 2>> f;
  // rank r contributes its own points (any rank may own them)
  for (unsigned int i = 0; i < 10; ++i)
    {
      const double th = 0.37 * i + 0.9 * rank();
      pts.emplace_back(20. * std::cos(th), 20. * std::sin(th));
      f.push_back(Tensor<1, 2>({1.e6 * (i + 1), -3.e5 * i}));
    }
  pts.emplace_back(0., 13.); // on the hole, a mesh vertex
  f.push_back(Tensor<1, 2>({2.e6, 5.e5}));
  auto rhs = ff.make_rhs();
  ff.add_point_forces(pts, f, rhs);

  FunctionFromFunctionObjects<2> v(
    {[](const Point<2> &x) { return 1. + 0.1 * x[0] - 0.03 * x[1]; },
     [](const Point<2> &x) { return -2. + 0.05 * x[0] + 0.2 * x[1]; }});
  const auto   V   = ff.interpolate(v);
  const double lhs = rhs * V;
  double       ref = 0., scale = 0.;
  for (unsigned int i = 0; i < pts.size(); ++i)
    {
      const double w = f[i][0] * v.value(pts[i], 0) + f[i][1] * v.value(pts[i], 1);
      ref += w;
      scale += std::abs(w);
    }
  ref   = Utilities::MPI::sum(ref, MPI_COMM_WORLD);
  scale = Utilities::MPI::sum(scale, MPI_COMM_WORLD);
  EXPECT_NEAR(lhs, ref, 1e-10 * scale);
}

// (b) Kirsch at the crown and the side wall with the in-situ tractions held on
// a box of half-width R = 100 a (far field >= 20 a). Test mesh: Q2, 32 cells
// around the hole, geometric rings (square cells), one global refinement:
// about 27k dofs. Tolerance 0.5 % for sigma_theta and u_r. Error
// budget: (i) the finite box changes the wall values by about 0.5 (a/R)^2
// (measured 1.8 % for u_r at the crown with R = 20 a, 0.45 % with 40 a,
// 0.1 % with 80 a: see fem/README.md), here below 0.1 %; (ii) the
// discretisation error of the wall stress at a mesh vertex, measured with
// the exact Kirsch tractions on the box: 0.18 % (crown), 0.31 % (side wall).
// sigma_r and tau_rtheta vanish at the wall only weakly (natural boundary
// condition): checked against 1 % of sigma_theta.
TEST(ElasticFarField, KirschCrownAndSideWall)
{
  ElasticFarFieldParameters prm;
  prm.hole_radius        = 13.;
  prm.box_width          = 200. * prm.hole_radius;
  prm.box_height         = 200. * prm.hole_radius;
  prm.sigma1             = 20.e6;
  prm.sigma3             = 10.e6;
  prm.degree             = 2;
  prm.cells_around_hole  = 32;
  prm.global_refinements = 1;
  prm.relative_tolerance = 1e-10;
  ElasticFarField<2> ff(MPI_COMM_WORLD, prm);
  ff.setup();
  ff.assemble();
  const auto stats = ff.solve(1.);
  EXPECT_GT(stats.iterations, 0u);

  const double          a = prm.hole_radius;
  std::vector<Point<2>> pts;
  if (rank() == 0)
    pts = {Point<2>(0., a), Point<2>(a, 0.)};
  const auto u     = ff.evaluate_displacement(pts);
  const auto sigma = ff.evaluate_stress(pts);
  const auto k     = kirsch_of(prm);
  for (unsigned int i = 0; i < pts.size(); ++i)
    {
      const double th = i == 0 ? 0.5 * pi : 0.;
      const auto   sp = cairn::fem::to_polar(-sigma[i], th); // compression +
      const auto   ke = k.polar_stress(a, th);
      const double ur = u[i][0] * std::cos(th) + u[i][1] * std::sin(th);
      const double ue = k.polar_displacement(a, th).u_r;
      EXPECT_NEAR(sp.sigma_theta, ke.sigma_theta, 5e-3 * std::abs(ke.sigma_theta))
        << (i == 0 ? "crown" : "side wall");
      EXPECT_NEAR(ur, ue, 5e-3 * std::abs(ue)) << (i == 0 ? "crown" : "side wall");
      // sigma_r and tau vanish at the wall: compare with the wall stress scale
      EXPECT_NEAR(sp.sigma_r, 0., 1e-2 * std::abs(ke.sigma_theta));
      EXPECT_NEAR(sp.tau_rtheta, 0., 1e-2 * std::abs(ke.sigma_theta));
    }
}

// (c) 1 and 2 ranks give the same answer to the solver tolerance: every rank
// also solves the problem alone (MPI_COMM_SELF) and compares. Tolerance 1e-7
// relative: both solves stop at a residual of 1e-12 |rhs|; the error of the
// iterate is at most cond(K) times that, cond(K) ~ 1e4 for this mesh.
TEST(ElasticFarField, OneAndTwoRanksAgree)
{
  ElasticFarFieldParameters prm;
  prm.cells_around_hole           = 16;
  prm.global_refinements          = 1;
  prm.relative_tolerance          = 1e-12;
  prm.sigma1_angle                = 30.;
  const std::vector<Point<2>> pts = sample_points(prm.hole_radius, 35., 20);

  ElasticFarField<2> world(MPI_COMM_WORLD, prm);
  world.setup();
  world.assemble();
  world.solve(0.7);
  const auto uw = world.evaluate_displacement(pts);
  const auto sw = world.evaluate_stress(pts);

  ElasticFarField<2> self(MPI_COMM_SELF, prm);
  self.setup();
  self.assemble();
  self.solve(0.7);
  const auto us = self.evaluate_displacement(pts);
  const auto ss = self.evaluate_stress(pts);

  double umax = 0., smax = 0.;
  for (unsigned int i = 0; i < pts.size(); ++i)
    {
      umax = std::max(umax, us[i].norm());
      smax = std::max(smax, (ss[i] - prm.in_situ_stress()).norm());
    }
  for (unsigned int i = 0; i < pts.size(); ++i)
    {
      EXPECT_LE((uw[i] - us[i]).norm(), 1e-7 * umax) << pts[i];
      EXPECT_LE((sw[i] - ss[i]).norm(), 1e-7 * smax) << pts[i];
    }
}

// (d) Maxwell-Betti reciprocity through the re-solve path (CG-AMG and the
// kept MUMPS factorization): the displacement
// at B due to a force at A, dotted with F_B, equals the converse, exactly for
// the symmetric discrete system (rollers: no rigid-motion post-processing).
// Tolerance 1e-7 relative from the solver tolerance 1e-12 (as in (c)).
TEST(ElasticFarField, ResolvePathIsReciprocal)
{
  for (const auto method : {cairn::fem::SolverMethod::cg_amg, cairn::fem::SolverMethod::direct})
    {
      ElasticFarFieldParameters prm;
      prm.cells_around_hole  = 16;
      prm.global_refinements = 1;
      prm.relative_tolerance = 1e-12;
      prm.outer_boundary     = OuterBoundary::rollers;
      prm.solver_method      = method;
      ElasticFarField<2> ff(MPI_COMM_WORLD, prm);
      ff.setup();
      ff.assemble();
      const Point<2>            A(20., 3.), B(-5., 22.);
      const Tensor<1, 2>        FA({1.e6, 2.e5}), FB({-3.e5, 8.e5});
      std::vector<Point<2>>     pa, pb;
      std::vector<Tensor<1, 2>> fa, fb;
      if (rank() == 0)
        pa = {A}, fa = {FA}, pb = {B}, fb = {FB};

      auto rhs = ff.make_rhs(), x = ff.make_rhs();
      ff.add_point_forces(pa, fa, rhs);
      ff.solve(rhs, x);
      ff.set_solution(x);
      const auto u_a = ff.evaluate_displacement(pb); // at B, force at A

      rhs = 0.;
      ff.add_point_forces(pb, fb, rhs);
      ff.solve(rhs, x);
      ff.set_solution(x);
      const auto u_b = ff.evaluate_displacement(pa); // at A, force at B
      if (rank() == 0)
        {
          const double wab = u_a[0] * FB, wba = u_b[0] * FA;
          EXPECT_NEAR(wab, wba, 1e-7 * std::abs(wab))
            << (method == cairn::fem::SolverMethod::direct ? "direct" : "cg");
          EXPECT_GT(std::abs(wab), 0.);
        }
    }
}

// (e) Bad input gives a one-line error that starts with the parameter path.
TEST(ElasticFarFieldParameters, BadInputIsRejected)
{
  const auto expect_error = [](const ElasticFarFieldParameters &p, const std::string &path) {
    try
      {
        p.validate();
        ADD_FAILURE() << "no error for " << path;
      }
    catch (const std::invalid_argument &e)
      {
        EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
      }
  };
  ElasticFarFieldParameters p;
  p.hole_radius = 40.;
  expect_error(p, "Geometry/hole radius");
  p                = {};
  p.youngs_modulus = -1.;
  expect_error(p, "Material/Young's modulus");
  p               = {};
  p.poisson_ratio = 0.5;
  expect_error(p, "Material/Poisson's ratio");
  p        = {};
  p.sigma3 = 30.e6;
  expect_error(p, "In-situ stress/sigma3");
  p                   = {};
  p.cells_around_hole = 12;
  expect_error(p, "Mesh/cells around hole");
  EXPECT_THROW(cairn::fem::parse_outer_boundary("fixed"), std::invalid_argument);
  EXPECT_NO_THROW(ElasticFarFieldParameters{}.validate());
}

// (f) Parameters through ParameterHandler; 2D assembly moduli are converted
// to the plane-strain moduli with the same Lame constants (REFERENCE.md 3.4):
// E_2D = 9 GPa, nu_2D = 0.5 give E = 9 * 2 / 2.25 = 8 GPa, nu = 1/3, and the
// shear modulus E_2D / (2 (1 + nu_2D)) = 3 GPa is unchanged. Exact up to
// round-off: tolerance 1e-12 relative.
TEST(ElasticFarFieldParameters, TwoDimensionalAssemblyModuli)
{
  ParameterHandler prm;
  ElasticFarFieldParameters::declare(prm);
  prm.parse_input_from_string("subsection Material\n"
                              "  set Young's modulus = 9e9\n"
                              "  set Poisson's ratio = 0.5\n"
                              "  set moduli = 2D assembly\n"
                              "end\n");
  ElasticFarFieldParameters p;
  p.parse(prm);
  EXPECT_NEAR(p.youngs_modulus, 8.e9, 1e-12 * 8.e9);
  EXPECT_NEAR(p.poisson_ratio, 1. / 3., 1e-12);
  EXPECT_NEAR(p.shear_modulus(), 3.e9, 1e-12 * 3.e9);
}
