// The set-ups the engine's unit tests share: a square domain, a linear law, a walled square
// box, and the pair of balls on the x axis that the tests of a single bond or contact load.
#pragma once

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
} // namespace cairn::dem::test
