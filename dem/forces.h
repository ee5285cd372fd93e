#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "balls.h"
#include "contact/kinematics.h"
#include "neighbor_search.h"
#include "walls.h"

namespace cairn::dem
{
  /// The pairs of one contact law with their history.
  template <typename Law>
  struct ContactStore
  {
    using State = typename Law::State;
    struct Pair
    {
      std::uint32_t i, j;
      State         s;
    };
    struct WallPair
    {
      std::uint32_t wall, i;
      State         s;
    };
    struct KeyedState
    {
      PairKey key; ///< ball pair, or {-1 - wall, ball id} for a wall contact
      State   s;
    };

    Law                   ball_law, wall_law;
    std::vector<Pair>     pairs;
    std::vector<PairKey>  keys; ///< keys[k] names pairs[k]; sorted
    std::vector<WallPair> wall_pairs;
    /// Histories to merge at the next rebuild (kept across a removal of balls).
    std::vector<KeyedState> pending;
  };

  /**
   * @brief The particle side's weight in an overlap band (bridging-domain blending, see
   * coupling/README.md): 1 inside r_inner, 0 beyond r_outer, linear in between, evaluated at
   * the middle of the two centres of a pair. A contact or bond force is multiplied by it;
   * its state (overlap, history, strength) is not. Only for non-periodic domains.
   */
  struct BlendZone
  {
    Vec2   centre  = Vec2::Zero();
    double r_inner = 0, r_outer = 0;

    /// Symmetric in (xa, xb) to the last bit (the sum is), so the pair kernel stays
    /// antisymmetric and rank-independent.
    double
    weight(const Vec2 &xa, const Vec2 &xb) const
    {
      const double r = (0.5 * (xa + xb) - centre).norm();
      if (r <= r_inner)
        return 1.0;
      if (r >= r_outer)
        return 0.0;
      return (r_outer - r) / (r_outer - r_inner);
    }
  };

  /// Constants of the force loops for one step.
  struct ForceContext
  {
    double dt;
    bool   periodic[2];
    double length[2];
    double viscous_normal, viscous_shear; ///< critical damping ratios of the contact dashpots
    const BlendZone *blend = nullptr;     ///< overlap-band weights; nullptr: all weights 1
    /// Overlap guard: a contact overlapping by more than this x the smaller radius is reported
    /// (ForceSums::overlap_*); infinity = off.
    double overlap_guard = HUGE_VAL;
  };

  /// Sums that the diagnostic steps collect.
  struct ForceSums
  {
    double contact_force = 0; ///< sum of |F| over active contacts
    long   contacts      = 0; ///< active (touching) contacts
    /// Parallel bonds (the bond loop): sum of |F| of their forces, and how many join balls
    /// that do not touch (a pair of its own for the mean force between pairs).
    double bond_force    = 0;
    long   bonds_apart   = 0;
    double strain_energy = 0; ///< J
    // Only with energy tracking (the Energy instantiation of the loops), every step:
    double slip_work    = 0; ///< J dissipated by Coulomb slip in this step
    double viscous_work = 0; ///< J dissipated by the viscous dashpots in this step
    // The first contact beyond the overlap guard in this step: local balls, -1 - wall for a
    // wall (overlap_i = none if there is none), and its overlap (m).
    static constexpr std::int64_t none      = -1000000000000LL;
    std::int64_t                  overlap_i = none, overlap_j = 0;
    double                        overlap = 0;
  };

  /**
   * @brief Contact forces of all ball pairs (the hot loop).
   *
   * Geometry (REFERENCE.md 3): d = x_b - x_a with the minimum image on periodic axes,
   * n = d/|d|, t = perp(n), overlap u_n = R_a + R_b - |d|, arms d_a = R_a - u_n/2,
   * d_b = R_b - u_n/2 (the contact point is in the middle of the overlap),
   * du_s = [(v_b - v_a).t - (omega_a d_a + omega_b d_b)] dt. Force on b: fn n + fs t, on a the
   * opposite; moment -d_a fs on a and -d_b fs on b.
   *
   * Why the result does not depend on the number of ranks, to the last bit: every quantity above
   * is exactly antisymmetric or symmetric under swapping a and b in IEEE arithmetic (negation is
   * exact and rounding is symmetric), so the rank that sees the pair as (b, a) computes exactly
   * the negated force; pairs are sorted by their global-id key, so each ball adds its contact
   * forces in increasing order of the partner's id on any decomposition; ghosts carry raw
   * positions and the minimum image is applied to the difference, identically everywhere.
   * Forces on ghosts are computed and discarded (each rank computes the pairs it shares).
   */
  template <typename Law, bool Diagnose, bool Energy = false>
  void
  compute_pair_forces(ContactStore<Law> &store, Balls &b, const ForceContext &ctx, ForceSums &sums)
  {
    const Law    &law = store.ball_law;
    const double  hx = 0.5 * ctx.length[0], hy = 0.5 * ctx.length[1];
    const bool    viscous = ctx.viscous_normal > 0 || ctx.viscous_shear > 0;
    Vec2 *const   x       = b.x.data();
    Vec2 *const   v       = b.v.data();
    Vec2 *const   f       = b.f.data();
    const double *r       = b.radius.data();
    const double *omega   = b.omega.data();
    double *const mom     = b.moment.data();
    for (auto &p : store.pairs)
      {
        const std::uint32_t i = p.i, j = p.j;
        Vec2                d = x[j] - x[i];
        if (ctx.periodic[0])
          {
            if (d.x() > hx)
              d.x() -= ctx.length[0];
            else if (d.x() < -hx)
              d.x() += ctx.length[0];
          }
        if (ctx.periodic[1])
          {
            if (d.y() > hy)
              d.y() -= ctx.length[1];
            else if (d.y() < -hy)
              d.y() += ctx.length[1];
          }
        const double rsum  = r[i] + r[j];
        const double dist2 = d.squaredNorm();
        if (dist2 >= rsum * rsum)
          {
            if constexpr (Energy)
              if (j < b.n_owned || b.id[i] < b.id[j])
                // the energy left in the springs (shear) is lost when the contact opens
                sums.slip_work += law.stored_energy(ContactKinematics{0, 0, 0, ctx.dt}, p.s);
            p.s = typename Law::State();
            continue;
          }
        const double dist    = std::sqrt(dist2);
        const Vec2   n       = d / dist;
        const Vec2   t       = perp(n);
        const double overlap = rsum - dist;
        if (overlap > ctx.overlap_guard * (r[i] < r[j] ? r[i] : r[j]) &&
            sums.overlap_i == ForceSums::none)
          {
            sums.overlap_i = i;
            sums.overlap_j = j;
            sums.overlap   = overlap;
          }
        const double da = r[i] - 0.5 * overlap, db = r[j] - 0.5 * overlap;
        const Vec2   dv = v[j] - v[i];
        // The shear increment of this step is projected on the tangent at the middle of the
        // step (positions x - v dt/2): with the tangent at the end of the step the incremental
        // shear spring gains energy when contacts rotate (+4e-4 of the total over 1e5 steps of
        // the energy test); the mid-step tangent makes the update time-symmetric.
        const Vec2                           dh = d - (0.5 * ctx.dt) * dv;
        const Vec2                           th = perp(dh / std::sqrt(dh.squaredNorm()));
        const double                         vt = dv.dot(th) - (omega[i] * da + omega[j] * db);
        const double                         vn = -dv.dot(n);
        const ContactKinematics              k{overlap, vn, vt * ctx.dt, ctx.dt};
        [[maybe_unused]] typename Law::State before;
        if constexpr (Energy)
          before = p.s;
        const ContactForce c  = law.compute(k, p.s);
        double             fn = c.fn, fs = c.fs;
        if constexpr (Energy)
          if (j < b.n_owned || b.id[i] < b.id[j])
            sums.slip_work += law.slip_work(k, before, p.s);
        if (viscous)
          {
            const double mi = b.mass[i], mj = b.mass[j];
            const double m  = mi * mj / (mi + mj);
            const double cn = 2 * ctx.viscous_normal * std::sqrt(m * law.normal_stiffness());
            const double cs = 2 * ctx.viscous_shear * std::sqrt(m * law.shear_stiffness());
            fn += cn * vn;
            fs -= cs * vt;
            if constexpr (Energy)
              if (j < b.n_owned || b.id[i] < b.id[j])
                sums.viscous_work += (cn * vn * vn + cs * vt * vt) * ctx.dt;
          }
        double w = 1.0;
        if (ctx.blend)
          {
            w = ctx.blend->weight(x[i], x[j]);
            fn *= w;
            fs *= w;
          }
        const Vec2 F = fn * n + fs * t;
        f[j] += F;
        f[i] -= F;
        mom[i] -= da * fs;
        mom[j] -= db * fs;
        if constexpr (Diagnose)
          {
            // A pair shared with a ghost is also computed by the ghost's owner (or, for a
            // periodic image, as its mirror): count it once, on the side of the smaller id.
            if (j < b.n_owned || b.id[i] < b.id[j])
              {
                sums.contact_force += std::sqrt(fn * fn + fs * fs);
                ++sums.contacts;
                sums.strain_energy += w * law.stored_energy(k, p.s);
              }
          }
      }
  }

  /**
   * @brief Wall reactions summed in fixed point (1/2^20 N, 1 N/m), so that the sum over the
   * balls of all ranks is exact and does not depend on the order: a servo wall then moves by
   * the same bits on any number of ranks.
   */
  struct WallSums
  {
    static constexpr double   force_scale = 1048576.0; // 2^20 per N
    std::vector<std::int64_t> values;                  // fx, fy, k_n sum, contacts per wall
    void
    reset(std::size_t walls)
    {
      values.assign(4 * walls, 0);
    }
    void
    add(std::size_t w, const Vec2 &f, double k)
    {
      values[4 * w] += std::llround(f.x() * force_scale);
      values[4 * w + 1] += std::llround(f.y() * force_scale);
      values[4 * w + 2] += std::llround(k);
      values[4 * w + 3] += 1;
    }
    Vec2
    force(std::size_t w) const
    {
      return Vec2(values[4 * w] / force_scale, values[4 * w + 1] / force_scale);
    }
    double
    stiffness(std::size_t w) const
    {
      return static_cast<double>(values[4 * w + 2]);
    }
    long
    contacts(std::size_t w) const
    {
      return static_cast<long>(values[4 * w + 3]);
    }
  };

  /**
   * @brief Contact forces between balls and walls; same law shape, the wall as body a
   * (no rotation, velocity of the wall). Adds the reaction to each wall's partial sums.
   */
  template <typename Law, bool Diagnose, bool Energy = false>
  void
  compute_wall_forces(ContactStore<Law>  &store,
                      Balls              &b,
                      std::vector<Wall>  &walls,
                      WallSums           &wall_sums,
                      const ForceContext &ctx,
                      ForceSums          &sums)
  {
    const Law &law = store.wall_law;
    for (auto &p : store.wall_pairs)
      {
        const Wall         &w = walls[p.wall];
        const std::uint32_t i = p.i;
        Vec2                n;
        const double        dist    = w.distance(b.x[i], n);
        const double        overlap = b.radius[i] - dist;
        if (overlap <= 0)
          {
            if constexpr (Energy)
              sums.slip_work += law.stored_energy(ContactKinematics{0, 0, 0, ctx.dt}, p.s);
            p.s = typename Law::State();
            continue;
          }
        if (overlap > ctx.overlap_guard * b.radius[i] && sums.overlap_i == ForceSums::none)
          {
            sums.overlap_i = i;
            sums.overlap_j = -1 - static_cast<std::int64_t>(p.wall);
            sums.overlap   = overlap;
          }
        const Vec2   t  = perp(n);
        const double db = b.radius[i] - 0.5 * overlap;
        const Vec2   dv = b.v[i] - w.velocity;
        // The normal of a wall is fixed over the segment (and rotates slowly at its ends): the
        // end-of-step tangent is the mid-step one to second order.
        const double                         vt = dv.dot(t) - b.omega[i] * db;
        const double                         vn = -dv.dot(n);
        const ContactKinematics              k{overlap, vn, vt * ctx.dt, ctx.dt};
        [[maybe_unused]] typename Law::State before;
        if constexpr (Energy)
          before = p.s;
        const ContactForce cf = law.compute(k, p.s);
        double             fn = cf.fn, fs = cf.fs;
        if constexpr (Energy)
          sums.slip_work += law.slip_work(k, before, p.s);
        if (ctx.viscous_normal > 0 || ctx.viscous_shear > 0)
          {
            const double m  = b.mass[i];
            const double cn = 2 * ctx.viscous_normal * std::sqrt(m * law.normal_stiffness());
            const double cs = 2 * ctx.viscous_shear * std::sqrt(m * law.shear_stiffness());
            fn += cn * vn;
            fs -= cs * vt;
            if constexpr (Energy)
              sums.viscous_work += (cn * vn * vn + cs * vt * vt) * ctx.dt;
          }
        const Vec2 F = fn * n + fs * t;
        b.f[i] += F;
        b.moment[i] -= db * fs;
        wall_sums.add(p.wall, -F, law.normal_stiffness());
        if constexpr (Diagnose)
          {
            sums.contact_force += std::sqrt(fn * fn + fs * fs);
            ++sums.contacts;
            sums.strain_energy += law.stored_energy(k, p.s);
          }
      }
  }
} // namespace cairn::dem
