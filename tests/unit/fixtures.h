// The set-ups the engine's unit tests share: a square domain, a linear law, a walled square
// box, the pair of balls on the x axis that the tests of a single bond or contact load, and a
// ball held on a floor by one creeping contact.
#pragma once

#include <mpi.h>

#include "dem/creep.h"
#include "dem/simulation.h"

namespace cairn::dem::test
{
  /// The square [-h, h]^2.
  inline Domain
  box(double h)
  {
    Domain d;
    d.lo = Vec2(-h, -h);
    d.hi = Vec2(h, h);
    return d;
  }

  inline LinearLaw
  linear_law(double kn, double ks, double mu)
  {
    LinearLaw l;
    l.kn = kn;
    l.ks = ks;
    l.mu = mu;
    return l;
  }

  /// Four walls on the sides of the square [-h, h]^2, their normals inward.
  struct SquareWalls
  {
    Wall floor, lid, left, right;
  };
  inline SquareWalls
  square_walls(double h)
  {
    SquareWalls w;
    w.floor.p0 = Vec2(-h, -h), w.floor.p1 = Vec2(h, -h);
    w.lid.p0 = Vec2(h, h), w.lid.p1 = Vec2(-h, h);
    w.left.p0 = Vec2(-h, h), w.left.p1 = Vec2(-h, -h);
    w.right.p0 = Vec2(h, -h), w.right.p1 = Vec2(h, h);
    return w;
  }
  /// Adds them in the order floor, lid, left, right (wall ids 0 to 3).
  inline void
  add_walls(Simulation &sim, const SquareWalls &w)
  {
    for (const auto &wall : {w.floor, w.lid, w.left, w.right})
      sim.add_wall(wall);
  }

  /// No local damping, time step dt: the balls of a test of one bond move only as prescribed.
  inline SimulationParameters
  undamped(double dt)
  {
    SimulationParameters p;
    p.local_damping = 0;
    p.time_step     = dt;
    return p;
  }

  /// Balls 0 and 1 of radius R on the x axis, centres at -(R + gap/2) and R + gap/2: their
  /// surfaces `gap` apart (gap < 0: overlapping by -gap). The pair a bond test bonds.
  struct BallPair
  {
    Balls::Record a, b;
  };
  inline BallPair
  ball_pair(double R, double gap, double density = 2700)
  {
    return {Simulation::make_ball(0, Vec2(-R - gap / 2, 0), R, density),
            Simulation::make_ball(1, Vec2(R + gap / 2, 0), R, density)};
  }
  /// The pair added to `sim`, which is then set up.
  inline void
  add_pair(Simulation &sim, const BallPair &pair)
  {
    sim.add_ball(pair.a);
    sim.add_ball(pair.b);
    sim.setup();
  }

  /// One ball (radius R = 0.05 m, 2650 kg/m^3) on a fixed floor (the wall y = 0, x from -1 to
  /// 1 m), its rotation fixed, pushed by `push` (push.y() < 0: onto the floor): its one
  /// ball-wall contact carries -push.y() in its normal and push.x() in its shear chain. Kelvin
  /// contacts of two shapes, normal K_m = 1e7, K_k = 5e6 N/m, C_k = 5e14 N s/m (t_r = 1e8 s),
  /// shear 5e6, 1e7, 2e14 (t_r = 2e7 s); local damping 0.7; creep steps from 2e6 s up to 1e9 s,
  /// each equilibrium to an unbalanced ratio below 1e-9. Built in equilibrium under the push
  /// (`converged`: whether the equilibrium got there).
  struct BallOnAWall
  {
    static constexpr double R = 0.05;
    const KelvinParameters  normal{1e7, 5e6, 5e14}, shear{5e6, 1e7, 2e14};
    const KelvinLaw         law;
    Simulation              sim;
    CreepStepper            stepper;
    bool                    converged = false;

    explicit BallOnAWall(const Vec2 &push)
      : law(normal, shear, 10.0, ViscoelasticIntegrator::exponential)
      , sim(MPI_COMM_WORLD, box(1), damped(), law, law)
      , stepper(creep_parameters())
    {
      Wall floor;
      floor.p0 = Vec2(-1, 0);
      floor.p1 = Vec2(1, 0);
      sim.add_wall(floor);
      auto b   = Simulation::make_ball(0, Vec2(0, R), R, 2650);
      b.fixity = dof_rotation;
      b.f_ext  = push;
      sim.add_ball(b);
      sim.setup();
      stepper.equilibrate(sim, converged);
    }

  private:
    static SimulationParameters
    damped()
    {
      SimulationParameters p;
      p.local_damping = 0.7;
      return p;
    }
    static CreepParameters
    creep_parameters()
    {
      CreepParameters cp;
      cp.equilibrium_ratio = 1e-9;
      cp.initial_step      = 2e6;
      cp.maximum_step      = 1e9;
      return cp;
    }
  };
} // namespace cairn::dem::test
