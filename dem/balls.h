#pragma once

#include <cstdint>
#include <vector>

#include "vec.h"

namespace cairn::dem
{
  /// Degrees of freedom of a disc, as bits of Balls::fixity.
  enum Dof : std::uint8_t
  {
    dof_x        = 1,
    dof_y        = 2,
    dof_rotation = 4,
    dof_all      = 7
  };

  /**
   * @brief The balls of one rank, as a structure of arrays.
   *
   * Indices [0, n_owned) are the balls this rank integrates; [n_owned, size()) are ghosts:
   * copies of balls owned elsewhere (or periodic images of own balls) that only take part in
   * contacts. Ghosts carry the owner's raw position (never shifted); `ghost_shift` is the
   * periodic offset used only to bin them next to the balls they touch.
   * A fixed degree of freedom keeps its velocity (zero or the prescribed one): forces do not
   * change it, positions still follow it.
   */
  struct Balls
  {
    std::vector<BallId>       id;
    std::vector<Vec2>         x;       ///< centre (m)
    std::vector<Vec2>         v;       ///< velocity (m/s), at the half step
    std::vector<Vec2>         f;       ///< contact force of this step (N)
    std::vector<Vec2>         f_ext;   ///< applied external force (N), constant until changed
    std::vector<double>       theta;   ///< rotation (rad)
    std::vector<double>       omega;   ///< angular velocity (rad/s)
    std::vector<double>       moment;  ///< contact moment of this step (N m)
    std::vector<double>       radius;  ///< (m)
    std::vector<double>       mass;    ///< (kg), rho pi R^2 t with t = 1 m
    std::vector<double>       inertia; ///< (kg m^2), m R^2 / 2
    std::vector<std::uint8_t> fixity;  ///< bits of Dof that are fixed
    /// Tether (a linear spring to a moving anchor, used by the overlap coupling): force
    /// tether_k (tether_x - x) is added to the ball every step; tether_ref is where the
    /// anchor is measured from (the ball's reference position). tether_k = 0: no tether.
    std::vector<double> tether_k;    ///< (N/m)
    std::vector<Vec2>   tether_x;    ///< anchor (m)
    std::vector<Vec2>   tether_ref;  ///< reference position (m)
    std::vector<Vec2>   ghost_shift; ///< size() - n_owned entries

    std::size_t n_owned = 0;

    std::size_t
    size() const
    {
      return id.size();
    }
    std::size_t
    n_ghosts() const
    {
      return size() - n_owned;
    }

    /// One ball's full record: what migrates between ranks and what a scene adds.
    struct Record
    {
      BallId       id         = 0;
      Vec2         x          = Vec2::Zero();
      Vec2         v          = Vec2::Zero();
      Vec2         f_ext      = Vec2::Zero();
      double       theta      = 0;
      double       omega      = 0;
      double       radius     = 0;
      double       mass       = 0;
      double       inertia    = 0;
      std::uint8_t fixity     = 0;
      double       tether_k   = 0;
      Vec2         tether_x   = Vec2::Zero();
      Vec2         tether_ref = Vec2::Zero();
    };

    Record
    record(std::size_t i) const
    {
      return {id[i],
              x[i],
              v[i],
              f_ext[i],
              theta[i],
              omega[i],
              radius[i],
              mass[i],
              inertia[i],
              fixity[i],
              tether_k[i],
              tether_x[i],
              tether_ref[i]};
    }

    /// Copies ball `from` into slot `to` (all per-ball fields except the per-step sums); used
    /// to compact the owned balls after migration or removal.
    void
    move(std::size_t from, std::size_t to)
    {
      id[to]         = id[from];
      x[to]          = x[from];
      v[to]          = v[from];
      f_ext[to]      = f_ext[from];
      theta[to]      = theta[from];
      omega[to]      = omega[from];
      radius[to]     = radius[from];
      mass[to]       = mass[from];
      inertia[to]    = inertia[from];
      fixity[to]     = fixity[from];
      tether_k[to]   = tether_k[from];
      tether_x[to]   = tether_x[from];
      tether_ref[to] = tether_ref[from];
    }

    /// Appends a ball (as owned if no ghosts exist yet, else at the end).
    void
    push_back(const Record &r)
    {
      id.push_back(r.id);
      x.push_back(r.x);
      v.push_back(r.v);
      f.push_back(Vec2::Zero());
      f_ext.push_back(r.f_ext);
      theta.push_back(r.theta);
      omega.push_back(r.omega);
      moment.push_back(0.0);
      radius.push_back(r.radius);
      mass.push_back(r.mass);
      inertia.push_back(r.inertia);
      fixity.push_back(r.fixity);
      tether_k.push_back(r.tether_k);
      tether_x.push_back(r.tether_x);
      tether_ref.push_back(r.tether_ref);
    }

    void
    resize(std::size_t n)
    {
      id.resize(n);
      x.resize(n);
      v.resize(n);
      f.resize(n);
      f_ext.resize(n);
      theta.resize(n);
      omega.resize(n);
      moment.resize(n);
      radius.resize(n);
      mass.resize(n);
      inertia.resize(n);
      fixity.resize(n);
      tether_k.resize(n);
      tether_x.resize(n);
      tether_ref.resize(n);
    }

    /// Drops all ghosts.
    void
    clear_ghosts()
    {
      resize(n_owned);
      ghost_shift.clear();
    }
  };
} // namespace cairn::dem
