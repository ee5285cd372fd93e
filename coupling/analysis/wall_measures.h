#pragma once

#include <mpi.h>

#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "coupling/analysis/notch_depth.h"
#include "dem/simulation.h"

namespace cairn::coupling
{
  /// The half angle of the sectors in which the wall measures average (rad): +-10 degrees.
  constexpr double wall_sector_half_angle = 10 * M_PI / 180;

  /**
   * @brief Mean radial displacement u . X/|X| of the points X whose direction lies within
   * `half_angle` of theta or of theta + pi (outward positive). X and u on rank 0 (other ranks
   * pass empty lists); the result on every rank, 0 if no point is in the sectors. Collective.
   */
  double
  mean_radial_displacement(const std::vector<dem::Vec2> &X,
                           const std::vector<dem::Vec2> &u,
                           double                        theta,
                           MPI_Comm                      comm,
                           double                        half_angle = wall_sector_half_angle);

  /**
   * @brief The wall's convergence along theta: the mean u_r of the wall balls (their positions
   * `wall` at the excavation) within 10 degrees of theta and theta + pi, outward positive;
   * `all` gathered on rank 0 (Simulation::gather_balls), the result on every rank. Collective.
   */
  double
  wall_convergence(const std::vector<dem::Balls::Record>  &all,
                   const std::map<dem::BallId, dem::Vec2> &wall,
                   double                                  theta,
                   MPI_Comm                                comm);

  /// The depths of the two notches (notch_depths) read on rank 0 from `cracks` (gathered
  /// there), on every rank. Collective.
  std::array<double, 2>
  failure_depths(const std::vector<dem::Crack> &cracks,
                 const NotchDepthParameters    &p,
                 MPI_Comm                       comm);

  /**
   * @brief sigma_theta (compression positive) in a sector ring beside the wall, the mean of the
   * two sectors |theta' - theta| <= 10 degrees and |theta' - theta - pi| <= 10 degrees of
   * r0 <= r < r1, each measured against a reference field sigma_theta(r, theta') averaged the
   * same way.
   */
  struct WallStress
  {
    const dem::Simulation                        &sim;
    std::function<double(double r, double theta)> reference; ///< sigma_theta, compression +
    const std::vector<dem::Balls::Record>        &all;       ///< gathered on rank 0
    double                                        porosity;  ///< of the packing (ball measure)
    MPI_Comm                                      comm;
    double                                        half_angle = wall_sector_half_angle;

    /// The Love-Weber average over the contact points of the ring, against the reference
    /// averaged over the ring's area (midpoint rule, 20 x 11 points of one sector).
    std::pair<double, double>
    contact_points(double theta, double r0, double r1) const;

    /// The same sector ring measured PFC's way (a measurement region of whole balls): (1 - n)
    /// times the balls' mean stress, against the reference at those balls' centres,
    /// volume-weighted (Simulation::ball_stress). Collective.
    std::pair<double, double>
    balls(double theta, double r0, double r1) const;
  };
} // namespace cairn::coupling
