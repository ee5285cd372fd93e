#include "overlap_coupling.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "dem/error.h"

namespace cairn::coupling
{
  using dem::Vec2;

  OverlapCoupling::OverlapCoupling(dem::Simulation &sim, const OverlapParameters &prm)
    : sim_(sim)
    , prm_(prm)
  {
    if (!prm.boundary && !(prm.r_outer > prm.r_inner && prm.r_inner > 0))
      throw InputError("Coupling/band: the outer radius must exceed the inner one (got " +
                       std::to_string(prm.r_inner) + ", " + std::to_string(prm.r_outer) + ")");
    if (!(prm.penalty > 0))
      throw InputError("Coupling/penalty factor: must be positive");
    dem::Balls &b = sim_.balls();
    long        n = 0;
    for (std::size_t i = 0; i < b.n_owned; ++i)
      if (prm.restored)
        n += b.tether_k[i] > 0 ? 1 : 0;
      else if (prm.boundary ? prm.boundary(b.x[i]) : (b.x[i] - prm.centre).norm() >= prm.r_inner)
        {
          b.tether_k[i]   = prm.penalty;
          b.tether_ref[i] = b.x[i];
          b.tether_x[i]   = b.x[i];
          ++n;
        }
    MPI_Allreduce(&n, &band_balls_, 1, MPI_LONG, MPI_SUM, sim_.comm());
    if (!prm.boundary)
      sim_.set_blend({prm.centre, prm.r_inner, prm.r_outer});
    sim_.request_rebuild(); // the tie stiffness enters the critical step
  }

  void
  OverlapCoupling::solve_at_step(fem::ElasticFarField<2>    &fe,
                                 const fem::LA::MPI::Vector &rhs,
                                 fem::LA::MPI::Vector       &x) const
  {
    try
      {
        fe.solve(rhs, x);
      }
    catch (const fem::SolveError &e)
      {
        // The guard of the coupled run: the step and the last checkpoint stay (the DEM state
        // is untouched by a failed solve).
        throw dem::GuardError("step " + std::to_string(sim_.step()) + ": " + e.what());
      }
  }

  Vec2
  OverlapCoupling::quantize(const Vec2 &u) const
  {
    const double q = prm_.quantum;
    return q > 0 ? Vec2(std::round(u.x() / q) * q, std::round(u.y() / q) * q) : u;
  }

  std::vector<std::size_t>
  OverlapCoupling::band_slots() const
  {
    const dem::Balls        &b = sim_.balls();
    std::vector<std::size_t> s;
    for (std::size_t i = 0; i < b.n_owned; ++i)
      if (b.tether_k[i] > 0)
        s.push_back(i);
    std::sort(s.begin(), s.end(), [&](std::size_t l, std::size_t r) { return b.id[l] < b.id[r]; });
    return s;
  }

  void
  OverlapCoupling::connect(fem::ElasticFarField<2> &far_field)
  {
    const auto &fp = far_field.parameters();
    if (std::abs(fp.hole_radius - prm_.r_inner) > 1e-9 * prm_.r_inner ||
        std::abs(fp.band_outer - prm_.r_outer) > 1e-9 * prm_.r_outer)
      throw InputError("Coupling/band: the far field's hole and band must be the band's "
                       "inner and outer radii");
    fe_                             = &far_field;
    const dem::Balls             &b = sim_.balls();
    std::vector<dealii::Point<2>> points;
    std::vector<double>           k;
    for (const std::size_t i : band_slots())
      {
        points.emplace_back(b.tether_ref[i].x(), b.tether_ref[i].y());
        k.push_back(b.tether_k[i]);
      }
    far_field.set_point_springs(points, k);
  }

  void
  OverlapCoupling::set_reference_strain(const Eigen::Matrix2d &eps0)
  {
    eps0_ = eps0;
  }

  double
  OverlapCoupling::exchange()
  {
    dem::Balls                       &b     = sim_.balls();
    const std::vector<std::size_t>    slots = band_slots();
    std::vector<Vec2>                 base(slots.size());
    std::vector<dealii::Point<2>>     points(slots.size());
    std::vector<dealii::Tensor<1, 2>> forces(slots.size());
    for (std::size_t k = 0; k < slots.size(); ++k)
      {
        const std::size_t i = slots[k];
        const Vec2       &X = b.tether_ref[i];
        base[k]             = X + eps0_ * (X - prm_.centre);
        points[k]           = dealii::Point<2>(X.x(), X.y());
        // The tie's pull on the continuum: k (x - X - eps0 X) enters its right-hand side.
        const Vec2 f = b.tether_k[i] * (b.x[i] - base[k]);
        forces[k][0] = f.x();
        forces[k][1] = f.y();
      }
    std::vector<dealii::Tensor<1, 2>> u(slots.size());
    if (fe_)
      {
        fem::LA::MPI::Vector rhs(fe_->unit_rhs());
        fe_->add_point_forces(points, forces, rhs);
        fem::LA::MPI::Vector x = fe_->make_rhs();
        solve_at_step(*fe_, rhs, x);
        fe_->set_solution(x);
        u = fe_->evaluate_displacement(points);
      }
    double change = 0, umax = 0;
    for (std::size_t k = 0; k < slots.size(); ++k)
      {
        const std::size_t i = slots[k];
        const Vec2        a = base[k] + quantize(Vec2(u[k][0], u[k][1]));
        change              = std::max(change, (a - b.tether_x[i]).norm());
        umax                = std::max(umax, Vec2(u[k][0], u[k][1]).norm());
        b.tether_x[i]       = a;
      }
    double loc[2] = {change, umax}, glob[2];
    MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_MAX, sim_.comm());
    max_u_ = glob[1];
    return glob[0];
  }

  double
  OverlapCoupling::coarse_correction(fem::ElasticFarField<2> &coarse)
  {
    dem::Balls                       &b     = sim_.balls();
    const double                      r_min = 1.0001 * coarse.parameters().hole_radius;
    const std::size_t                 n     = b.n_owned;
    std::vector<dealii::Point<2>>     points(n);
    std::vector<dealii::Tensor<1, 2>> forces(n);
    const Vec2                        g = sim_.parameters().gravity;
    for (std::size_t i = 0; i < n; ++i)
      {
        Vec2         p = b.x[i] - prm_.centre;
        const double r = p.norm();
        Vec2 f = b.f[i] + b.f_ext[i] + b.mass[i] * g + b.tether_k[i] * (b.tether_x[i] - b.x[i]);
        if (r < r_min)
          {
            p = r > 0 ? Vec2(p * (r_min / r)) : Vec2(r_min, 0);
            f = Vec2::Zero();
          }
        if (b.fixity[i] & dem::dof_x)
          f.x() = 0;
        if (b.fixity[i] & dem::dof_y)
          f.y() = 0;
        points[i]    = dealii::Point<2>(p.x(), p.y());
        forces[i][0] = f.x();
        forces[i][1] = f.y();
      }
    fem::LA::MPI::Vector rhs = coarse.make_rhs();
    coarse.add_point_forces(points, forces, rhs);
    fem::LA::MPI::Vector x = coarse.make_rhs();
    solve_at_step(coarse, rhs, x);
    coarse.set_solution(x);
    const auto                            u = coarse.evaluate_displacement(points);
    std::unordered_map<dem::BallId, Vec2> du;
    double                                umax = 0;
    for (std::size_t i = 0; i < n; ++i)
      {
        // Boundary balls (full particle model) stay at their prescribed displacement.
        du[b.id[i]] =
          prm_.boundary && b.tether_k[i] > 0 ? Vec2::Zero() : quantize(Vec2(u[i][0], u[i][1]));
        umax = std::max(umax, du[b.id[i]].norm());
      }
    sim_.displace([&](const dem::Balls::Record &r) { return du.at(r.id); });
    double glob = umax;
    MPI_Allreduce(&umax, &glob, 1, MPI_DOUBLE, MPI_MAX, sim_.comm());
    return glob;
  }

  RelaxResult
  OverlapCoupling::relax(const RelaxControl                             &c,
                         const std::function<void(const RelaxResult &)> &progress,
                         fem::ElasticFarField<2>                        *coarse)
  {
    RelaxResult r;
    auto        cracks = [&]() -> long {
      const auto &d = sim_.diagnostics();
      return d.cracks_tension + d.cracks_shear;
    };
    long          last_cracks = cracks();
    std::uint64_t last_break  = 0; // step (of this call) of the last change in the crack count
    auto          converged   = [&] {
      return r.ratio < c.ratio_tolerance && r.anchor_change < c.anchor_tolerance &&
             r.steps >= c.min_steps && (last_break == 0 || r.steps - last_break >= c.quiet_steps);
    };
    if (c.start)
      {
        r = c.start->result;
        if (c.start->last_cracks >= 0)
          last_cracks = c.start->last_cracks;
        last_break = c.start->last_break;
        // The saved state is that of an exchange whose convergence test had not run yet
        // (at_exchange comes first): run it before cycling on.
        if (converged())
          {
            r.converged = true;
            return r;
          }
      }
    while (r.steps < c.max_steps)
      {
        sim_.cycle(c.interval);
        r.steps += c.interval;
        if (coarse && c.coarse_every > 0 && r.exchanges % c.coarse_every == c.coarse_every - 1 &&
            r.steps > c.coarse_from)
          {
            coarse_correction(*coarse);
            r.steps += 1;
          }
        r.anchor_change = exchange();
        ++r.exchanges;
        r.ratio = sim_.diagnostics().unbalanced_ratio;
        if (progress)
          progress(r);
        if (cracks() != last_cracks)
          {
            last_cracks = cracks();
            last_break  = r.steps;
          }
        if (c.at_exchange)
          c.at_exchange(RelaxState{r, last_break, last_cracks});
        if (converged())
          {
            r.converged = true;
            break;
          }
      }
    return r;
  }

  OverlapCoupling::TieForces
  OverlapCoupling::tie_forces() const
  {
    // Summed on rank 0 over the band balls in increasing id order, then broadcast: the same
    // bits on any rank count (the forces nearly cancel, so a sum per rank and then over the
    // ranks would depend on the partition in its last digits).
    const std::vector<dem::Balls::Record> all     = sim_.gather_balls(); // rank 0, sorted by id
    double                                sums[4] = {0, 0, 0, 0};
    long                                  n       = 0;
    for (const auto &b : all)
      if (b.tether_k > 0)
        {
          const Vec2 f = b.tether_k * (b.tether_x - b.x);
          const Vec2 r = b.x - prm_.centre;
          sums[0] += f.x();
          sums[1] += f.y();
          sums[2] += r.x() * f.y() - r.y() * f.x();
          sums[3] += f.norm();
          ++n;
        }
    MPI_Bcast(sums, 4, MPI_DOUBLE, 0, sim_.comm());
    MPI_Bcast(&n, 1, MPI_LONG, 0, sim_.comm());
    TieForces t;
    t.sum       = Vec2(sums[0], sums[1]);
    t.moment    = sums[2];
    t.magnitude = sums[3];
    t.balls     = n;
    return t;
  }
} // namespace cairn::coupling
