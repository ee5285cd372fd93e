#pragma once
// A bonded pair between a fixed ball and a ball pulled by a constant force, held in creep
// steps: the set-up of the stress-corrosion tests (test_stress_corrosion.cc for parallel
// bonds, test_flat_joint_corrosion.cc for flat joints), and the quadrature of their references.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstring>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include "dem/creep.h"
#include "dem/simulation.h"
#include "fixtures.h"

namespace cairn::dem::test
{
  /// int_a^b f by composite Simpson with n (even) intervals.
  template <typename Fn>
  double
  simpson(Fn f, double a, double b, int n = 4000)
  {
    const double h   = (b - a) / n;
    double       sum = f(a) + f(b);
    for (int k = 1; k < n; ++k)
      sum += (k % 2 ? 4 : 2) * f(a + k * h);
    return sum * h / 3;
  }

  /// Damped, with an explicit step well below the bonded pairs' critical one in both tests
  /// (1.5e-4 s; the engine's estimate at setup sees no bond yet).
  inline SimulationParameters
  pulled_pair_parameters()
  {
    SimulationParameters p;
    p.local_damping = 0.7;
    p.time_step     = 2e-5;
    return p;
  }

  /// The law of the balls' contact: 1e8 N/m, friction 0.5.
  inline LinearLaw
  pulled_pair_law()
  {
    return linear_law(1e8, 1e8, 0.5);
  }

  /// The wall's law: 1e10 N/m, critical step 4.6e-5 s.
  inline LinearLaw
  stop_law()
  {
    return linear_law(1e10, 0, 0);
  }

  /// A stiff wall normal to x at x: it catches the pulled ball after its bond breaks.
  inline Wall
  stop_wall_at(double x)
  {
    Wall w;
    w.p0 = Vec2(x, -0.5);
    w.p1 = Vec2(x, 0.5);
    return w;
  }

  struct PulledPair
  {
    std::unique_ptr<Simulation>   sim;
    std::unique_ptr<CreepStepper> stepper;
  };

  /// Balls of radius r, 1e-6 m apart, the first fixed, the second free along x only; `bond`
  /// installed with tensile strength `strength` (shear ten times it); the stop wall at
  /// x_wall; creep steps of up to 1e15 s whose radius loss is bounded by `fraction`. The
  /// force F is applied in 8 increments, each to equilibrium: a load applied at once
  /// overshoots (up to 2 F undamped) and would break the bond.
  template <typename BondLaw>
  PulledPair
  pulled_pair(const BondLaw &bond,
              double         strength,
              double         r,
              double         force,
              double         x_wall,
              double         fraction)
  {
    const LinearLaw law = pulled_pair_law();
    PulledPair      p;
    p.sim = std::make_unique<Simulation>(
      MPI_COMM_WORLD, box(1), pulled_pair_parameters(), law, stop_law());
    p.sim->add_wall(stop_wall_at(x_wall));
    BallPair pair = ball_pair(r, 1e-6);
    pair.a.fixity = dof_all;
    pair.b.fixity = dof_y | dof_rotation;
    add_pair(*p.sim, pair);
    BondStrengths s;
    s.tensile_mean = strength;
    s.shear_mean   = 10 * strength;
    EXPECT_EQ(p.sim->install_bonds(bond, s, 2e-6), 1);
    CreepParameters cp;
    cp.initial_step        = 1e15;
    cp.maximum_step        = 1e15;
    cp.equilibrium_ratio   = 1e-10;
    cp.maximum_radius_loss = fraction;
    p.stepper              = std::make_unique<CreepStepper>(cp);
    bool converged         = false;
    for (int k = 1; k <= 8; ++k)
      {
        p.sim->set_external_force(1, Vec2(k * force / 8, 0));
        p.stepper->equilibrate(*p.sim, converged);
      }
    EXPECT_TRUE(converged);
    EXPECT_EQ(p.sim->diagnostics().bonds, 1);
    return p;
  }

  /// The pair resumed from a checkpoint of `p` written now: a new engine of the pair's
  /// parameters and laws (with the stop wall at x_wall, if given, as the original has it)
  /// reads it, and a new stepper of p's creep parameters starts from p's creep state. `p` is
  /// left as it is; both step on alike.
  inline PulledPair
  resumed(const PulledPair &p, std::optional<double> x_wall = std::nullopt)
  {
    std::stringstream file;
    p.sim->write_checkpoint(file);
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    const LinearLaw law = pulled_pair_law();
    PulledPair      r;
    r.sim = std::make_unique<Simulation>(
      MPI_COMM_WORLD, box(1), pulled_pair_parameters(), law, stop_law());
    if (x_wall)
      r.sim->add_wall(stop_wall_at(*x_wall));
    std::stringstream in(rank == 0 ? file.str() : std::string());
    r.sim->read_checkpoint(in);
    r.stepper = std::make_unique<CreepStepper>(p.stepper->parameters(), p.stepper->state());
    return r;
  }

  /// Expects each engine to hold one bond, the same to the bit (checked on rank 0, which
  /// gathers them).
  inline void
  expect_same_bond(const Simulation &a, const Simulation &b)
  {
    const auto ba = a.gather_bonds(), bb = b.gather_bonds();
    int        rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank != 0)
      return;
    ASSERT_EQ(ba.size(), 1u);
    ASSERT_EQ(bb.size(), 1u);
    EXPECT_EQ(std::memcmp(&ba[0], &bb[0], sizeof(BondRecord)), 0);
  }

  /// Expects the two engines' balls at the same positions, to the bit (rank 0 gathers them).
  inline void
  expect_same_positions(const Simulation &a, const Simulation &b)
  {
    const auto xa = a.gather_balls(), xb = b.gather_balls();
    ASSERT_EQ(xa.size(), xb.size());
    for (std::size_t k = 0; k < xa.size(); ++k)
      EXPECT_EQ(std::memcmp(xa[k].x.data(), xb[k].x.data(), 2 * sizeof(double)), 0);
  }

  inline long
  cracks(const Simulation &sim)
  {
    return sim.diagnostics().cracks_tension + sim.diagnostics().cracks_shear;
  }

  /// Creep steps until the first crack (at most 100 000): the creep time then (the steps'
  /// sum) and the count of creep steps.
  inline std::pair<double, long>
  creep_to_failure(PulledPair &p)
  {
    long n = 0;
    while (cracks(*p.sim) == 0 && n < 100000)
      {
        p.stepper->step(*p.sim);
        ++n;
      }
    return {p.stepper->state().creep_time, n};
  }
} // namespace cairn::dem::test
