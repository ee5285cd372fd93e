// A bonded hexagonal lattice of equal discs filling a disc, for the coupling tests: its
// constants are known in closed form (REFERENCE.md 3.3).
#pragma once

#include <mpi.h>

#include <cmath>
#include <memory>
#include <vector>

#include "coupling/elasticity.h"
#include "dem/simulation.h"

namespace cairn::test
{
  struct Lattice
  {
    static constexpr double R = 0.1, density = 2700, kn = 2e9, ks = 2e9, bond_modulus = 20e9;
    std::unique_ptr<dem::Simulation> sim;
    std::vector<dem::Vec2>           X; ///< the balls' positions by id
    long                             bonds = 0;

    /// Touching balls (spacing 2 R) with centres in r <= r_pack; rows at y = (j + 1/2) h (no
    /// row on the x axis); unbreakable bonds if `bonded`.
    Lattice(double r_pack, bool bonded)
    {
      dem::Domain d;
      d.lo = dem::Vec2(-r_pack - 8 * R, -r_pack - 8 * R);
      d.hi = -d.lo;
      dem::SimulationParameters p;
      dem::LinearLaw            law;
      law.kn         = kn;
      law.ks         = ks;
      law.mu         = 0.5;
      sim            = std::make_unique<dem::Simulation>(MPI_COMM_WORLD, d, p, law, law);
      const double L = 2 * R, h = L * std::sqrt(3.0) / 2;
      const int    n = static_cast<int>(std::ceil(r_pack / h)) + 1;
      for (int j = -n; j <= n; ++j)
        for (int i = -n - 1; i <= n + 1; ++i)
          {
            const dem::Vec2 x((i + 0.5 * (std::abs(j) % 2)) * L, (j + 0.5) * h);
            if (x.norm() <= r_pack)
              {
                sim->add_ball(
                  dem::Simulation::make_ball(static_cast<dem::BallId>(X.size()), x, R, density));
                X.push_back(x);
              }
          }
      sim->setup();
      if (bonded)
        {
          dem::BondStrengths unbreakable;
          unbreakable.tensile_mean = unbreakable.shear_mean = 1e300;
          bonds = sim->install_bonds(bond(), unbreakable, 1e-9 * R);
        }
    }

    static dem::ParallelBondLaw
    bond()
    {
      dem::ParallelBondLaw b;
      b.modulus         = bond_modulus;
      b.stiffness_ratio = 1;
      return b;
    }

    /// REFERENCE.md 3.3: the lattice's 2D Lame constants, contact and bond springs in parallel.
    static coupling::Lame
    lame(bool bonded)
    {
      const auto sec = bond().section(R, R);
      return coupling::Lame::hexagonal_lattice(kn + (bonded ? sec.kn * sec.area : 0),
                                               ks + (bonded ? sec.ks * sec.area : 0));
    }

    /// Normal stiffness of a bonded pair, contact and bond (N/m): the ties' stiffness.
    static double
    pair_normal_stiffness()
    {
      const auto sec = bond().section(R, R);
      return kn + sec.kn * sec.area;
    }

    /// 1 - n of the hexagonal lattice: pi R^2 over the cell area (sqrt(3)/2) (2R)^2.
    static double
    solid_fraction()
    {
      return M_PI / (2 * std::sqrt(3.0));
    }
  };
} // namespace cairn::test
