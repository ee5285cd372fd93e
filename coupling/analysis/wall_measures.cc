#include "coupling/analysis/wall_measures.h"

#include "coupling/elasticity.h"

namespace cairn::coupling
{
  using dem::Vec2;

  double
  mean_radial_displacement(const std::vector<Vec2> &X,
                           const std::vector<Vec2> &u,
                           const double             theta,
                           MPI_Comm                 comm,
                           const double             half_angle)
  {
    double s = 0;
    long   n = 0;
    for (std::size_t k = 0; k < X.size(); ++k)
      {
        const double th = std::atan2(X[k].y(), X[k].x());
        if (std::abs(std::remainder(th - theta, M_PI)) > half_angle)
          continue;
        s += u[k].dot(X[k].normalized());
        ++n;
      }
    double v[2] = {s, double(n)};
    MPI_Bcast(v, 2, MPI_DOUBLE, 0, comm);
    return v[1] > 0 ? v[0] / v[1] : 0.0;
  }

  double
  wall_convergence(const std::vector<dem::Balls::Record> &all,
                   const std::map<dem::BallId, Vec2>     &wall,
                   const double                           theta,
                   MPI_Comm                               comm)
  {
    std::vector<Vec2> X, u;
    for (const auto &b : all)
      {
        const auto f = wall.find(b.id);
        if (f == wall.end())
          continue;
        X.push_back(f->second);
        u.push_back(b.x - f->second);
      }
    return mean_radial_displacement(X, u, theta, comm);
  }

  std::array<double, 2>
  failure_depths(const std::vector<dem::Crack> &cracks,
                 const NotchDepthParameters    &p,
                 MPI_Comm                       comm)
  {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    std::array<double, 2> depth = {{p.radius, p.radius}};
    if (rank == 0)
      depth = notch_depths(cracks, p);
    MPI_Bcast(depth.data(), 2, MPI_DOUBLE, 0, comm);
    return depth;
  }

  std::pair<double, double>
  WallStress::contact_points(const double theta, const double r0, const double r1) const
  {
    const double half = half_angle;
    const double area = 2 * half * 0.5 * (r1 * r1 - r0 * r0);
    // The Love-Weber stress of each of the two sectors, read in the frame of its axis.
    double st = 0, st_ref = 0;
    for (const double th : {theta, theta + M_PI})
      {
        const Mat2 s = sim.average_stress(
          [&](const Vec2 &x) {
            const double r = x.norm();
            return r >= r0 && r < r1 &&
                   std::abs(std::remainder(std::atan2(x.y(), x.x()) - th, 2 * M_PI)) <= half;
          },
          area);
        st += 0.5 * polar_stress(s, th)[1];
      }
    // The reference averaged over the sector ring about theta (midpoint rule, 20 x 11 points).
    double wsum = 0;
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j <= 10; ++j)
        {
          const double r = r0 + (i + 0.5) / 20 * (r1 - r0), t = -half + j * half / 5;
          st_ref += reference(r, theta + t) * r; // area weight r dr dtheta
          wsum += r;
        }
    return {st, st_ref / wsum};
  }

  std::pair<double, double>
  WallStress::balls(const double theta, const double r0, const double r1) const
  {
    const double half     = half_angle;
    auto         in_wedge = [&](const Vec2 &x, double th) {
      const double r = x.norm();
      return r >= r0 && r < r1 &&
             std::abs(std::remainder(std::atan2(x.y(), x.x()) - th, 2 * M_PI)) <= half;
    };
    double st = 0;
    for (const double th : {theta, theta + M_PI})
      {
        const auto bs = sim.ball_stress([&](const Vec2 &x) { return in_wedge(x, th); });
        if (bs.volume > 0)
          st += 0.5 * (1 - porosity) * polar_stress(bs.moment / bs.volume, th)[1];
      }
    double k[2] = {0, 0};
    for (const auto &b : all) // gathered on rank 0
      if (in_wedge(b.x, theta) || in_wedge(b.x, theta + M_PI))
        {
          const double v = b.radius * b.radius;
          k[0] += v * reference(b.x.norm(), std::atan2(b.x.y(), b.x.x()));
          k[1] += v;
        }
    MPI_Bcast(k, 2, MPI_DOUBLE, 0, comm);
    return {st, k[1] > 0 ? k[0] / k[1] : 0.0};
  }
} // namespace cairn::coupling
