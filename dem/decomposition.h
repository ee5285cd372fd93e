#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "balls.h"
#include "domain.h"

namespace cairn::dem
{
  /**
   * @brief Spatial decomposition of the balls into slabs along x, with ghosts and migration.
   *
   * Rank p owns x in [cut[p], cut[p+1]); the cuts are set once from the initial positions so
   * that every rank owns about the same number of balls. The outer slabs extend to infinity on a
   * non-periodic x axis. Ghosts: every ball closer than `ghost_width` to a slab face is copied to
   * the neighbouring rank (on a periodic axis the neighbour of the last rank is the first, and a
   * single rank is its own neighbour); on a periodic y axis every rank also makes the y images of
   * its own and ghost balls. With ghost_width >= the largest pair cut-off (2 R_max + skin), each
   * rank sees every contact of its own balls.
   *
   * Ghost positions are the owner's raw positions; the contact kernel uses the minimum-image
   * convention, so the force on a ball is computed with the same floating-point operations on
   * any number of ranks (see forces.h for why that makes runs bitwise identical).
   */
  class Decomposition
  {
  public:
    Decomposition(MPI_Comm comm, const Domain &domain, double ghost_width);

    /// Sets the slab cuts from the x of all initial balls (the same list on every rank).
    void
    set_cuts(const std::vector<double> &all_x);

    /// Sets the slab cuts exactly (from a checkpoint; the same list on every rank).
    void
    restore_cuts(const std::vector<double> &cuts)
    {
      cuts_ = cuts;
    }

    bool
    owns(const Vec2 &x) const;

    /**
     * Moves owned balls that left this rank's slab to the neighbour that owns them now. Balls
     * flagged in `leaving_to` get the extra bytes `payload[dir]` sent along (dir 0 = left,
     * 1 = right); `received` gets the neighbours' payloads. Ghosts must be cleared first.
     * Returns the number of balls that left.
     */
    std::size_t
    migrate(Balls                    &balls,
            std::vector<std::int8_t> &direction,
            const std::vector<char> (&payload)[2],
            std::vector<char> &received);

    /// Direction (-1 none, 0 left, 1 right) an owned ball at x must migrate to.
    int
    migration_direction(const Vec2 &x) const;

    /// Wraps owned positions into the box on periodic axes.
    void
    wrap(Balls &balls) const;

    /// Builds the ghost layer (after migrate) and remembers who sends what.
    void
    build_ghosts(Balls &balls);

    /// Refreshes ghost x, v, omega from their owners (every step).
    void
    update_ghosts(Balls &balls);

    int
    rank() const
    {
      return rank_;
    }
    int
    n_ranks() const
    {
      return size_;
    }
    MPI_Comm
    comm() const
    {
      return comm_;
    }
    const Domain &
    domain() const
    {
      return domain_;
    }
    double
    ghost_width() const
    {
      return ghost_width_;
    }
    const std::vector<double> &
    cuts() const
    {
      return cuts_;
    }

  private:
    MPI_Comm            comm_;
    int                 rank_ = 0, size_ = 1;
    Domain              domain_;
    double              ghost_width_;
    std::vector<double> cuts_;
    int                 neighbour_[2] = {-1, -1}; ///< left and right neighbour rank, -1 for none

    // Ghost exchange pattern, per direction: local indices sent, and where received ones go.
    std::vector<std::uint32_t> send_[2];
    std::size_t                recv_begin_[2] = {0, 0}, recv_count_[2] = {0, 0};
    // y images: source local index -> ghost slot (contiguous from y_begin_).
    std::vector<std::uint32_t> y_source_;
    std::size_t                y_begin_ = 0;

    std::vector<double> sendbuf_, recvbuf_;
  };
} // namespace cairn::dem
