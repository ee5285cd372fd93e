#include "decomposition.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "error.h"

namespace cairn::dem
{
  namespace
  {
    constexpr double inf = std::numeric_limits<double>::infinity();

    /// Exchanges byte buffers with a neighbour (or copies to self).
    void
    exchange_bytes(MPI_Comm                 comm,
                   int                      dest,
                   int                      source,
                   const std::vector<char> &out,
                   std::vector<char>       &in,
                   int                      tag)
    {
      int rank;
      MPI_Comm_rank(comm, &rank);
      if (dest == rank && source == rank)
        {
          in = out;
          return;
        }
      unsigned long long n_out = out.size(), n_in = 0;
      MPI_Sendrecv(&n_out,
                   1,
                   MPI_UNSIGNED_LONG_LONG,
                   dest < 0 ? MPI_PROC_NULL : dest,
                   tag,
                   &n_in,
                   1,
                   MPI_UNSIGNED_LONG_LONG,
                   source < 0 ? MPI_PROC_NULL : source,
                   tag,
                   comm,
                   MPI_STATUS_IGNORE);
      if (source < 0)
        n_in = 0;
      in.resize(n_in);
      MPI_Sendrecv(out.data(),
                   static_cast<int>(dest < 0 ? 0 : n_out),
                   MPI_BYTE,
                   dest < 0 ? MPI_PROC_NULL : dest,
                   tag + 1,
                   in.data(),
                   static_cast<int>(n_in),
                   MPI_BYTE,
                   source < 0 ? MPI_PROC_NULL : source,
                   tag + 1,
                   comm,
                   MPI_STATUS_IGNORE);
    }

    template <typename T>
    void
    append_bytes(std::vector<char> &buf, const T &value)
    {
      const std::size_t n = buf.size();
      buf.resize(n + sizeof(T));
      std::memcpy(buf.data() + n, &value, sizeof(T));
    }
  } // namespace

  Decomposition::Decomposition(MPI_Comm comm, const Domain &domain, const double ghost_width)
    : comm_(comm)
    , domain_(domain)
    , ghost_width_(ghost_width)
  {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
    cuts_.assign(size_ + 1, 0.0);
    cuts_.front() = domain_.periodic[0] ? domain_.lo.x() : -inf;
    cuts_.back()  = domain_.periodic[0] ? domain_.hi.x() : inf;
    for (int d = 0; d < 2; ++d)
      if (domain_.periodic[d] && domain_.length(d) < 2 * ghost_width_)
        throw InputError(std::string("Domain: the periodic ") + (d ? "y" : "x") +
                         " length must be at least twice the contact reach " +
                         std::to_string(ghost_width_) + " m (2 R_max + skin)");
    const bool periodic_x = domain_.periodic[0];
    neighbour_[0]         = rank_ > 0 ? rank_ - 1 : (periodic_x ? size_ - 1 : -1);
    neighbour_[1]         = rank_ < size_ - 1 ? rank_ + 1 : (periodic_x ? 0 : -1);
  }

  void
  Decomposition::set_cuts(const std::vector<double> &all_x)
  {
    if (size_ == 1)
      return;
    std::vector<double> xs = all_x;
    std::sort(xs.begin(), xs.end());
    for (int p = 1; p < size_; ++p)
      {
        const std::size_t k = xs.size() * p / size_;
        cuts_[p]            = xs.empty() ? domain_.lo.x() + p * domain_.length(0) / size_ : xs[k];
      }
    // Slabs thinner than the ghost width would need ghosts from two ranks away.
    for (int p = 0; p < size_; ++p)
      {
        const double lo = p == 0 ? (domain_.periodic[0] ? domain_.lo.x() : -inf) : cuts_[p];
        const double hi =
          p == size_ - 1 ? (domain_.periodic[0] ? domain_.hi.x() : inf) : cuts_[p + 1];
        if (hi - lo < ghost_width_)
          throw InputError("MPI: " + std::to_string(size_) +
                           " ranks give slabs thinner than the contact reach (" +
                           std::to_string(ghost_width_) + " m); use fewer ranks");
      }
  }

  bool
  Decomposition::owns(const Vec2 &x) const
  {
    return x.x() >= cuts_[rank_] && x.x() < cuts_[rank_ + 1];
  }

  int
  Decomposition::migration_direction(const Vec2 &x) const
  {
    if (size_ == 1)
      return -1;
    if (x.x() < cuts_[rank_])
      return 0;
    if (x.x() >= cuts_[rank_ + 1])
      return 1;
    return -1;
  }

  void
  Decomposition::wrap(Balls &balls) const
  {
    for (int d = 0; d < 2; ++d)
      {
        if (!domain_.periodic[d])
          continue;
        const double lo = domain_.lo[d], hi = domain_.hi[d], L = hi - lo;
        for (std::size_t i = 0; i < balls.n_owned; ++i)
          {
            double &c = balls.x[i][d];
            if (c >= hi)
              c -= L;
            else if (c < lo)
              c += L;
          }
      }
  }

  std::size_t
  Decomposition::migrate(Balls                    &balls,
                         std::vector<std::int8_t> &direction,
                         const std::vector<char> (&payload)[2],
                         std::vector<char> &received)
  {
    received.clear();
    if (size_ == 1)
      return 0;
    std::vector<char> out[2];
    for (int dir = 0; dir < 2; ++dir)
      {
        std::size_t count = 0;
        for (std::size_t i = 0; i < balls.n_owned; ++i)
          count += direction[i] == dir;
        append_bytes(out[dir], static_cast<std::uint64_t>(count));
        for (std::size_t i = 0; i < balls.n_owned; ++i)
          if (direction[i] == dir)
            append_bytes(out[dir], balls.record(i));
        out[dir].insert(out[dir].end(), payload[dir].begin(), payload[dir].end());
      }
    // Compact the staying balls, keeping their order.
    std::size_t keep = 0;
    for (std::size_t i = 0; i < balls.n_owned; ++i)
      if (direction[i] < 0)
        {
          if (keep != i)
            balls.move(i, keep);
          ++keep;
        }
    const std::size_t left = balls.n_owned - keep;
    balls.n_owned          = keep;
    balls.resize(keep);

    // Phase 0 sends left and receives from the right; phase 1 the opposite.
    for (int dir = 0; dir < 2; ++dir)
      {
        std::vector<char> in;
        exchange_bytes(comm_, neighbour_[dir], neighbour_[1 - dir], out[dir], in, 100 + 2 * dir);
        if (in.empty())
          continue;
        std::uint64_t count;
        std::memcpy(&count, in.data(), sizeof count);
        std::size_t pos = sizeof count;
        for (std::uint64_t k = 0; k < count; ++k, pos += sizeof(Balls::Record))
          {
            Balls::Record r;
            std::memcpy(static_cast<void *>(&r), in.data() + pos, sizeof r);
            balls.push_back(r);
          }
        balls.n_owned = balls.size();
        received.insert(received.end(), in.begin() + pos, in.end());
      }
    direction.assign(balls.n_owned, -1);
    return left;
  }

  void
  Decomposition::build_ghosts(Balls &balls)
  {
    balls.clear_ghosts();
    const double w = ghost_width_;
    const double L = domain_.length(0);

    // x direction: to the left neighbour go the balls near the lower cut, to the right
    // neighbour those near the upper cut. Periodic wrap sets the binning shift.
    for (int dir = 0; dir < 2; ++dir)
      {
        send_[dir].clear();
        if (neighbour_[dir] < 0)
          continue;
        for (std::uint32_t i = 0; i < balls.n_owned; ++i)
          {
            const double xi = balls.x[i].x();
            if (dir == 0 ? xi < cuts_[rank_] + w : xi >= cuts_[rank_ + 1] - w)
              send_[dir].push_back(i);
          }
      }
    for (int dir = 0; dir < 2; ++dir)
      {
        // What goes `dir` comes in from the other side.
        const int         dest = neighbour_[dir], source = neighbour_[1 - dir];
        std::vector<char> out, in;
        for (const std::uint32_t i : send_[dir])
          append_bytes(out, balls.record(i));
        if (dest >= 0 || source >= 0)
          exchange_bytes(comm_, dest, source, out, in, 200 + 2 * dir);
        recv_begin_[dir] = balls.size();
        recv_count_[dir] = in.size() / sizeof(Balls::Record);
        // A ball received from the right neighbour across the periodic seam (we are the last
        // rank) sits at x + L for binning; from the left across the seam at x - L.
        const bool seam  = dir == 0 ? rank_ == size_ - 1 : rank_ == 0;
        Vec2       shift = Vec2::Zero();
        if (domain_.periodic[0] && seam)
          shift.x() = dir == 0 ? L : -L;
        for (std::size_t k = 0; k < recv_count_[dir]; ++k)
          {
            Balls::Record r;
            std::memcpy(static_cast<void *>(&r), in.data() + k * sizeof r, sizeof r);
            balls.push_back(r);
            balls.ghost_shift.push_back(shift);
          }
      }

    // y images of owned and x-ghost balls, made locally.
    y_source_.clear();
    y_begin_ = balls.size();
    if (domain_.periodic[1])
      {
        const double      lo = domain_.lo.y(), hi = domain_.hi.y(), Ly = hi - lo;
        const std::size_t n = balls.size();
        std::vector<Vec2> shifts;
        for (std::uint32_t i = 0; i < n; ++i)
          {
            const Vec2 base =
              i < balls.n_owned ? Vec2::Zero() : balls.ghost_shift[i - balls.n_owned];
            const double yi = balls.x[i].y();
            if (yi < lo + w)
              {
                y_source_.push_back(i);
                shifts.push_back(base + Vec2(0, Ly));
              }
            if (yi >= hi - w)
              {
                y_source_.push_back(i);
                shifts.push_back(base + Vec2(0, -Ly));
              }
          }
        for (std::size_t k = 0; k < y_source_.size(); ++k)
          {
            balls.push_back(balls.record(y_source_[k]));
            balls.ghost_shift.push_back(shifts[k]);
          }
      }
  }

  void
  Decomposition::update_ghosts(Balls &balls)
  {
    constexpr int per_ball = 5; // x, y, vx, vy, omega
    for (int dir = 0; dir < 2; ++dir)
      {
        const int dest = neighbour_[dir], source = neighbour_[1 - dir];
        if (dest < 0 && source < 0)
          continue;
        sendbuf_.resize(per_ball * send_[dir].size());
        double *s = sendbuf_.data();
        for (const std::uint32_t i : send_[dir])
          {
            *s++ = balls.x[i].x();
            *s++ = balls.x[i].y();
            *s++ = balls.v[i].x();
            *s++ = balls.v[i].y();
            *s++ = balls.omega[i];
          }
        recvbuf_.resize(per_ball * recv_count_[dir]);
        if (dest == rank_ && source == rank_)
          recvbuf_ = sendbuf_;
        else
          MPI_Sendrecv(sendbuf_.data(),
                       dest < 0 ? 0 : static_cast<int>(sendbuf_.size()),
                       MPI_DOUBLE,
                       dest < 0 ? MPI_PROC_NULL : dest,
                       300 + dir,
                       recvbuf_.data(),
                       static_cast<int>(recvbuf_.size()),
                       MPI_DOUBLE,
                       source < 0 ? MPI_PROC_NULL : source,
                       300 + dir,
                       comm_,
                       MPI_STATUS_IGNORE);
        const double *r = recvbuf_.data();
        for (std::size_t k = 0; k < recv_count_[dir]; ++k)
          {
            const std::size_t g = recv_begin_[dir] + k;
            balls.x[g]          = Vec2(r[0], r[1]);
            balls.v[g]          = Vec2(r[2], r[3]);
            balls.omega[g]      = r[4];
            r += per_ball;
          }
      }
    for (std::size_t k = 0; k < y_source_.size(); ++k)
      {
        const std::size_t g = y_begin_ + k, s = y_source_[k];
        balls.x[g]     = balls.x[s];
        balls.v[g]     = balls.v[s];
        balls.omega[g] = balls.omega[s];
      }
  }
} // namespace cairn::dem
