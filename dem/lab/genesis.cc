#include "genesis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "dem/error.h"
#include "dem/random.h"

namespace cairn::dem
{
  namespace
  {
    /// Four servo walls around [lo, hi], each longer than its side so the corners stay closed
    /// while they move; drawn so that their inward normals point into the box (walls.h).
    std::vector<Wall>
    container(const Vec2 &lo, const Vec2 &hi)
    {
      const double m = 0.2 * std::max(hi.x() - lo.x(), hi.y() - lo.y());
      Wall         left, bottom, right, top;
      left.p0   = Vec2(lo.x(), hi.y() + m);
      left.p1   = Vec2(lo.x(), lo.y() - m);
      bottom.p0 = Vec2(lo.x() - m, lo.y());
      bottom.p1 = Vec2(hi.x() + m, lo.y());
      right.p0  = Vec2(hi.x(), lo.y() - m);
      right.p1  = Vec2(hi.x(), hi.y() + m);
      top.p0    = Vec2(hi.x() + m, hi.y());
      top.p1    = Vec2(lo.x() - m, hi.y());
      return {left, bottom, right, top};
    }

    void
    set_friction(ContactModel &m, double mu)
    {
      std::visit([mu](auto &law) { law.mu = mu; }, m);
    }
  } // namespace

  double
  porosity(const std::vector<Balls::Record> &balls, const Vec2 &lo, const Vec2 &hi)
  {
    double solid = 0;
    for (const auto &b : balls)
      solid += M_PI * b.radius * b.radius;
    return 1 - solid / ((hi.x() - lo.x()) * (hi.y() - lo.y()));
  }

  double
  porosity_in(const std::vector<Balls::Record> &balls, const Vec2 &lo, const Vec2 &hi)
  {
    // Void fraction of the points of a 400 x 400 grid of cell centres in [lo, hi], with the
    // balls binned on a grid of 2 R_max cells.
    double rmax = 0;
    for (const auto &b : balls)
      rmax = std::max(rmax, b.radius);
    const Vec2 L = hi - lo;
    if (!(L.x() > 0 && L.y() > 0) || rmax == 0)
      return 1.0;
    const Vec2   glo = lo - Vec2(rmax, rmax);
    const long   nx  = std::max(1L, long((L.x() + 2 * rmax) / (2 * rmax)));
    const long   ny  = std::max(1L, long((L.y() + 2 * rmax) / (2 * rmax)));
    const double cx = (L.x() + 2 * rmax) / nx, cy = (L.y() + 2 * rmax) / ny;
    std::vector<std::vector<std::size_t>> grid(nx * ny);
    for (std::size_t k = 0; k < balls.size(); ++k)
      {
        const long gx = long(std::floor((balls[k].x.x() - glo.x()) / cx));
        const long gy = long(std::floor((balls[k].x.y() - glo.y()) / cy));
        if (gx >= 0 && gy >= 0 && gx < nx && gy < ny)
          grid[gy * nx + gx].push_back(k);
      }
    const int m     = 400;
    long      voids = 0;
    for (int iy = 0; iy < m; ++iy)
      for (int ix = 0; ix < m; ++ix)
        {
          const Vec2 p     = lo + Vec2((ix + 0.5) * L.x() / m, (iy + 0.5) * L.y() / m);
          const long gx    = long(std::floor((p.x() - glo.x()) / cx));
          const long gy    = long(std::floor((p.y() - glo.y()) / cy));
          bool       solid = false;
          for (long y = std::max(0L, gy - 1); y <= std::min(ny - 1, gy + 1) && !solid; ++y)
            for (long x = std::max(0L, gx - 1); x <= std::min(nx - 1, gx + 1) && !solid; ++x)
              for (const std::size_t k : grid[y * nx + x])
                if ((balls[k].x - p).squaredNorm() < balls[k].radius * balls[k].radius)
                  {
                    solid = true;
                    break;
                  }
          voids += !solid;
        }
    return double(voids) / (double(m) * m);
  }

  namespace
  {
    /// One-line errors for settings no genesis can work with.
    void
    check_parameters(const SpecimenParameters &prm)
    {
      require_positive(prm.width_parameter, prm.width);
      require_positive(prm.height_parameter, prm.height);
      require_positive("Specimen/minimum radius", prm.rmin);
      require_positive("Specimen/density", prm.density);
      if (prm.rmax < prm.rmin)
        throw InputError("Specimen/maximum radius: must not be below the minimum radius");
      if (!(prm.porosity > 0.05 && prm.porosity < 0.6))
        throw InputError("Specimen/porosity: must be in (0.05, 0.6), got " +
                         format_number(prm.porosity));
      require_positive("Specimen/isotropic stress", prm.isotropic_stress);
      require_positive("Specimen/stress tolerance", prm.stress_tolerance);
      require_positive("Specimen/ratio tolerance", prm.ratio_tolerance);
      for (const auto &[name, size] :
           {std::pair(prm.width_parameter, prm.width), std::pair(prm.height_parameter, prm.height)})
        if (size < 6 * prm.rmax)
          throw InputError(name + ": the container must be at least 6 maximum radii wide (" +
                           format_number(6 * prm.rmax) + " m), got " + format_number(size) + " m");
    }

    /// Number of balls that fill the box at the target porosity: E[R^2] of the uniform radius
    /// distribution in [rmin, rmax] is (rmax^3 - rmin^3) / (3 (rmax - rmin)).
    long
    ball_count(const SpecimenParameters &prm)
    {
      const double r2 = prm.rmax > prm.rmin ? (std::pow(prm.rmax, 3) - std::pow(prm.rmin, 3)) /
                                                (3 * (prm.rmax - prm.rmin)) :
                                              prm.rmin * prm.rmin;
      const long   n  = std::lround((1 - prm.porosity) * prm.width * prm.height / (M_PI * r2));
      if (n < 4)
        throw InputError(prm.width_parameter + ": the container holds fewer than 4 balls");
      return n;
    }

    /**
     * Random positions without overlap at `initial` x the radii drawn uniformly in
     * [rmin, rmax], inside [0, W] x [0, H] (walls) or anywhere in the doubly periodic cell
     * (minimum image). Rejection on a grid of cells of the largest diameter, so that each try
     * looks at 9 cells (all cells if the periodic grid is narrower than 3).
     */
    void
    place_balls(Simulation               &sim,
                const SpecimenParameters &prm,
                long                      n,
                double                    initial,
                bool                      periodic,
                Random                   &rng)
    {
      const double W = prm.width, H = prm.height;
      // Radii drawn uniformly in [rmin, rmax], then all scaled by one factor so that they
      // fill exactly 1 - porosity of the box at full size (as PFC does): the sampling scatter
      // of sum R^2 (about 1/sqrt(n)) would otherwise shift the porosity by +-0.01 at n = 400.
      std::vector<double> radii(n);
      double              solid = 0;
      for (auto &R : radii)
        {
          R = prm.rmin + (prm.rmax - prm.rmin) * rng.uniform();
          solid += M_PI * R * R;
        }
      const double fit  = std::sqrt((1 - prm.porosity) * W * H / solid);
      const double cell = 2 * initial * fit * prm.rmax;
      const long   nx = std::max(1L, long(W / cell)), ny = std::max(1L, long(H / cell));
      const double cx_len = W / nx, cy_len = H / ny; // cells tile the box exactly
      std::vector<std::vector<std::size_t>> grid(nx * ny);
      std::vector<Vec2>                     xs;
      std::vector<double>                   rs;
      auto                                  image = [&](Vec2 d) {
        if (periodic)
          {
            d.x() -= W * std::round(d.x() / W);
            d.y() -= H * std::round(d.y() / H);
          }
        return d;
      };
      for (long k = 0; k < n; ++k)
        {
          const double R      = initial * fit * radii[k];
          bool         placed = false;
          for (int attempt = 0; attempt < 10000 && !placed; ++attempt)
            {
              const Vec2 x     = periodic ? Vec2(rng.uniform(0, W), rng.uniform(0, H)) :
                                            Vec2(rng.uniform(R, W - R), rng.uniform(R, H - R));
              const long cx    = std::min(nx - 1, long(x.x() / cx_len));
              const long cy    = std::min(ny - 1, long(x.y() / cy_len));
              bool       free  = true;
              auto       check = [&](long gx, long gy) {
                for (const std::size_t j : grid[gy * nx + gx])
                  if (image(xs[j] - x).squaredNorm() < (rs[j] + R) * (rs[j] + R))
                    return false;
                return true;
              };
              if (periodic && (nx < 3 || ny < 3))
                for (long g = 0; g < nx * ny && free; ++g)
                  free = check(g % nx, g / nx);
              else
                for (long oy = -1; oy <= 1 && free; ++oy)
                  for (long ox = -1; ox <= 1 && free; ++ox)
                    {
                      long gx = cx + ox, gy = cy + oy;
                      if (periodic)
                        gx = (gx + nx) % nx, gy = (gy + ny) % ny;
                      else if (gx < 0 || gy < 0 || gx >= nx || gy >= ny)
                        continue;
                      free = check(gx, gy);
                    }
              if (free)
                {
                  grid[cy * nx + cx].push_back(xs.size());
                  xs.push_back(x);
                  rs.push_back(R);
                  placed = true;
                }
            }
          if (!placed)
            throw InputError("Specimen/porosity: cannot place the balls at half radius; "
                             "the target porosity is too low");
        }
      for (std::size_t k = 0; k < xs.size(); ++k)
        sim.add_ball(Simulation::make_ball(static_cast<BallId>(k), xs[k], rs[k], prm.density));
    }

    /// The genesis' loops that hold safe points, in the order the genesis runs them.
    enum class Phase : std::uint32_t
    {
      expansion,      ///< expand(): a radius-expansion stage
      dissipation,    ///< expand(): a chunk letting the kinetic energy out
      install,        ///< the first RadiusServo::install()
      floaters,       ///< eliminate_floaters(): a chunk of a round
      finish_install, ///< RadiusServo::finish(): its install()
      settle_relax,   ///< RadiusServo::settle(): a chunk of relax()
      settle_unload   ///< RadiusServo::settle(): a chunk of the quasi-static unloading
    };

    /**
     * Where a genesis is and the variables its loops carry from chunk to chunk: what its
     * checkpoints hold besides the simulation. `resuming` is true from the start of a resumed
     * genesis until it reaches the safe point it was saved at: the code before that point is
     * skipped (the phases before it, the iterations of its loops before it) and the variables
     * are those saved.
     */
    struct Cursor
    {
      const GenesisCheckpoints *hooks    = nullptr;
      bool                      resuming = false;
      Phase                     phase    = Phase::expansion;
      std::int64_t              loop = 0, round = 0; ///< the loop's iteration; floater round
      std::uint64_t             random = 0;          ///< Random::state() after the placement
      // RadiusServo
      double              gain      = 0.25;
      std::int32_t        last_sign = 0;
      std::vector<double> history; ///< p after each chunk of install() and relax()
      // eliminate_floaters
      std::vector<BallId> r0_ids;
      std::vector<double> r0_radii;
      std::int64_t        floaters_removed = 0;
      // RadiusServo::finish and settle
      std::uint64_t finish_start = 0, finish_max = 0;
      double        up = 0, scale = 1, scale_jammed = 0;

      explicit Cursor(const GenesisCheckpoints *h)
        : hooks(h)
      {
        if (!h || h->saved.empty())
          return;
        ByteReader r(h->saved);
        phase = static_cast<Phase>(r.get<std::uint32_t>());
        r.get(loop);
        r.get(round);
        r.get(random);
        r.get(gain);
        r.get(last_sign);
        r.get(history);
        r.get(r0_ids);
        r.get(r0_radii);
        r.get(floaters_removed);
        r.get(finish_start);
        r.get(finish_max);
        r.get(up);
        r.get(scale);
        r.get(scale_jammed);
        resuming = true;
      }

      void
      write(ByteWriter &w) const
      {
        w.put(static_cast<std::uint32_t>(phase));
        w.put(loop);
        w.put(round);
        w.put(random);
        w.put(gain);
        w.put(last_sign);
        w.put(history);
        w.put(r0_ids);
        w.put(r0_radii);
        w.put(floaters_removed);
        w.put(finish_start);
        w.put(finish_max);
        w.put(up);
        w.put(scale);
        w.put(scale_jammed);
      }

      /// A safe point at iteration `i` of phase `p`'s loop (collective).
      void
      safe_point(const Simulation &sim, Phase p, std::int64_t i)
      {
        phase = p;
        loop  = i;
        if (hooks && hooks->safe_point)
          hooks->safe_point(sim, [this](ByteWriter &w) { write(w); });
      }

      /// Resuming and saved after phase p: p is skipped.
      bool
      past(Phase p) const
      {
        return resuming && phase > p;
      }
      /// Resuming and saved in phase p: the caller continues after iteration `loop` of its
      /// loop, and the run is no longer before its safe point.
      bool
      resume_in(Phase p)
      {
        if (!(resuming && phase == p))
          return false;
        resuming = false;
        return true;
      }
    };

    /**
     * The genesis' simulation at its start: the balls placed at random (the random stream
     * seeded by Specimen/seed), the walls added (`add_walls`) and setup(); resuming, the walls
     * added and the simulation and the random stream restored from the checkpoint instead.
     */
    void
    start(Simulation                  &sim,
          const SpecimenParameters    &prm,
          long                         n,
          double                       initial,
          bool                         periodic,
          Cursor                      &cursor,
          const std::function<void()> &add_walls)
    {
      Random rng(cursor.resuming ? cursor.random : prm.seed);
      if (!cursor.resuming)
        place_balls(sim, prm, n, initial, periodic, rng);
      cursor.random = rng.state(); // no draws after the placement so far
      add_walls();
      if (cursor.resuming)
        cursor.hooks->restore(sim);
      else
        sim.setup();
    }

    /// Radius expansion by 1/initial in 20 stages, each relaxed for 400 steps, then the kinetic
    /// energy is let out (the box fixed).
    void
    expand(Simulation                                                  &sim,
           double                                                       initial,
           const std::function<void(const Simulation &, const char *)> &progress,
           Cursor                                                      &cursor)
    {
      const int stages = 20;
      if (cursor.past(Phase::dissipation))
        return;
      int s = 0;
      if (cursor.past(Phase::expansion))
        s = stages;
      else if (cursor.resume_in(Phase::expansion))
        s = static_cast<int>(cursor.loop) + 1;
      for (; s < stages; ++s)
        {
          sim.scale_radii(std::pow(1.0 / initial, 1.0 / stages));
          sim.cycle(400);
          progress(sim, "expansion");
          cursor.safe_point(sim, Phase::expansion, s);
        }
      int k = cursor.resume_in(Phase::dissipation) ? static_cast<int>(cursor.loop) + 1 : 0;
      for (; k < 100 && sim.diagnostics().unbalanced_ratio > 1e-2; ++k)
        {
          sim.cycle(200);
          cursor.safe_point(sim, Phase::dissipation, k);
        }
    }

    long
    count_floaters(const Simulation &sim, int min_contacts)
    {
      const auto counts   = sim.contact_counts();
      long       floaters = 0, total = 0;
      for (const int c : counts)
        floaters += c < min_contacts;
      MPI_Allreduce(&floaters, &total, 1, MPI_LONG, MPI_SUM, sim.comm());
      return total;
    }

    /// Where the balls may be: a box with walls, or a doubly periodic cell.
    struct Container
    {
      Vec2 lo, hi;
      bool periodic = false;
    };

    /// A floater's new centre and radius.
    struct Growth
    {
      BallId id;
      Vec2   x;
      double r;
    };

    /**
     * The floaters' new centres and radii (rank 0, from the gathered balls): each floater
     * (fewer than min_contacts touching contacts, walls included) in id order is moved to the
     * centre of the largest disc that fits in its cage, f* = max_x min_k (|x - x_k| - R_k)
     * (walls: distance to the wall), found by pattern search within one radius of its centre,
     * and takes the radius f* (1 + 1e-6) (a touch, overlap 1e-6 R, below the overlaps of the
     * isotropic stress), capped at growth_cap x its radius r0 at the start. Growing in place
     * by a few per cent instead would overlap a cage wall by as much and shake the whole
     * packing (forces of 1e4 x the confining ones, walls pushed out).
     */
    constexpr double overlap_factor = 2.0;

    std::vector<Growth>
    fill_cages(std::vector<Balls::Record>      balls,
               const Container                &c,
               int                             min_contacts,
               const std::map<BallId, double> &r0,
               double                          growth_cap,
               double                          r_limit,
               double                          overlaps  = overlap_factor,
               double                          precision = 1e-6)
    {
      double rmax = 0;
      for (const auto &b : balls)
        rmax = std::max(rmax, b.radius);
      const Vec2 L     = c.hi - c.lo;
      auto       image = [&](Vec2 d) {
        if (c.periodic)
          {
            d.x() -= L.x() * std::round(d.x() / L.x());
            d.y() -= L.y() * std::round(d.y() / L.y());
          }
        return d;
      };
      // Grid over the container, cells of 4 R_max: the cage of a floater (radius at most
      // growth_cap R_max, centre moved at most R_max) lies within 3.25 R_max of its centre.
      const double cell = 4 * growth_cap * rmax;
      const long   nx = std::max(1L, long(L.x() / cell)), ny = std::max(1L, long(L.y() / cell));
      auto         cell_of = [&](const Vec2 &x, long &cx, long &cy) {
        cx = std::clamp(long(std::floor((x.x() - c.lo.x()) / L.x() * nx)), 0L, nx - 1);
        cy = std::clamp(long(std::floor((x.y() - c.lo.y()) / L.y() * ny)), 0L, ny - 1);
      };
      std::vector<std::vector<std::size_t>> grid(nx * ny);
      for (std::size_t k = 0; k < balls.size(); ++k)
        {
          long cx, cy;
          cell_of(balls[k].x, cx, cy);
          grid[cy * nx + cx].push_back(k);
        }
      auto neighbours = [&](std::size_t i) {
        std::vector<std::size_t> out;
        long                     cx, cy;
        cell_of(balls[i].x, cx, cy);
        std::set<long> cells;
        for (long oy = -1; oy <= 1; ++oy)
          for (long ox = -1; ox <= 1; ++ox)
            {
              long gx = cx + ox, gy = cy + oy;
              if (c.periodic)
                gx = (gx % nx + nx) % nx, gy = (gy % ny + ny) % ny;
              else if (gx < 0 || gy < 0 || gx >= nx || gy >= ny)
                continue;
              cells.insert(gy * nx + gx);
            }
        for (const long g : cells)
          for (const std::size_t k : grid[g])
            if (k != i)
              out.push_back(k);
        return out;
      };
      // Mean overlap of the touching pairs: a grown floater overlaps its cage by as much, so
      // that its contacts carry the typical force and survive the relaxation that follows.
      double overlap_sum = 0;
      long   touching    = 0;
      for (std::size_t i = 0; i < balls.size(); ++i)
        for (const std::size_t k : neighbours(i))
          if (k > i)
            {
              const double gap =
                image(balls[k].x - balls[i].x).norm() - balls[i].radius - balls[k].radius;
              if (gap < 0)
                overlap_sum -= gap, ++touching;
            }
      const double        overlap = touching > 0 ? overlap_sum / touching : 0.0;
      std::vector<Growth> out;
      for (std::size_t i = 0; i < balls.size(); ++i)
        {
          const auto near = neighbours(i);
          // Clearance of a disc centred at x: to the nearest ball surface and wall.
          auto clearance = [&](const Vec2 &x) {
            double f = std::numeric_limits<double>::infinity();
            for (const std::size_t k : near)
              f = std::min(f, image(x - balls[k].x).norm() - balls[k].radius);
            if (!c.periodic)
              f = std::min(
                {f, x.x() - c.lo.x(), c.hi.x() - x.x(), x.y() - c.lo.y(), c.hi.y() - x.y()});
            return f;
          };
          Balls::Record &b        = balls[i];
          int            contacts = 0;
          for (const std::size_t k : near)
            {
              const double r = b.radius + balls[k].radius;
              contacts += image(balls[k].x - b.x).squaredNorm() < r * r;
            }
          if (!c.periodic)
            for (const double w :
                 {b.x.x() - c.lo.x(), c.hi.x() - b.x.x(), b.x.y() - c.lo.y(), c.hi.y() - b.x.y()})
              contacts += w < b.radius;
          if (contacts >= min_contacts)
            continue;
          // Pattern search for the cage centre.
          Vec2   x = b.x;
          double f = clearance(x), h = 0.25 * b.radius;
          for (int it = 0; it < 400 && h > precision * b.radius; ++it)
            {
              bool better = false;
              for (int dir = 0; dir < 8; ++dir)
                {
                  const double a = dir * M_PI / 4;
                  const Vec2   y = x + h * Vec2(std::cos(a), std::sin(a));
                  if ((y - b.x).norm() > b.radius)
                    continue;
                  if (const double g = clearance(y); g > f)
                    {
                      f = g, x = y, better = true;
                      break;
                    }
                }
              if (!better)
                h *= 0.5;
            }
          const auto   start = r0.find(b.id);
          const double cap =
            std::min(r_limit, growth_cap * (start != r0.end() ? start->second : b.radius));
          const double r = std::min(f + overlaps * overlap + 1e-9 * b.radius, cap);
          if (!(r > b.radius))
            continue; // squeezed, not caged: stays a floater
          b.x      = x;
          b.radius = r;
          out.push_back({b.id, x, r});
        }
      return out;
    }

    /**
     * Floaters are grown into their cages (fill_cages) while `hold` keeps the stress and the
     * assembly relaxes (to the unbalanced-force ratio `ratio` or 10^4 steps), up to 6 rounds;
     * those still floating are removed (Potyondy & Cundall 2004, section 2.2: floaters grown
     * or removed). Returns the number removed.
     */
    long
    eliminate_floaters(Simulation                                                  &sim,
                       const SpecimenParameters                                    &prm,
                       const std::function<Container()>                            &box,
                       double                                                       growth_cap,
                       const std::function<void()>                                 &hold,
                       const std::function<void(const Simulation &, const char *)> &progress,
                       Cursor                                                      &cursor)
    {
      if (cursor.past(Phase::floaters))
        return cursor.floaters_removed;
      int rank;
      MPI_Comm_rank(sim.comm(), &rank);
      const bool resumed = cursor.resume_in(Phase::floaters);
      if (!resumed)
        {
          // The radii at the start (rank 0's gathered balls; a checkpoint keeps them).
          cursor.r0_ids.clear();
          cursor.r0_radii.clear();
          for (const auto &b : sim.gather_balls())
            {
              cursor.r0_ids.push_back(b.id);
              cursor.r0_radii.push_back(b.radius);
            }
        }
      std::map<BallId, double> r0;
      for (std::size_t k = 0; k < cursor.r0_ids.size(); ++k)
        r0[cursor.r0_ids[k]] = cursor.r0_radii[k];
      // A resumed round continues after the chunk it was saved at.
      int round = resumed ? static_cast<int>(cursor.round) : 0;
      int k0    = resumed ? static_cast<int>(cursor.loop) + 1 : 0;
      for (bool grown = resumed; round < 6; ++round, grown = false, k0 = 0)
        {
          if (!grown)
            {
              const long floaters = count_floaters(sim, prm.min_contacts);
              if (floaters == 0)
                break;
              std::vector<Growth> g;
              if (rank == 0)
                g = fill_cages(sim.gather_balls(),
                               box(),
                               prm.min_contacts,
                               r0,
                               growth_cap,
                               sim.parameters().max_radius / 1.01);
              else
                sim.gather_balls();
              unsigned long long n = g.size();
              MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, sim.comm());
              if (n == 0)
                break;
              g.resize(n);
              MPI_Bcast(static_cast<void *>(g.data()),
                        static_cast<int>(n * sizeof(Growth)),
                        MPI_BYTE,
                        0,
                        sim.comm());
              std::map<BallId, const Growth *> by_id;
              for (const auto &e : g)
                by_id[e.id] = &e;
              auto &balls = sim.balls();
              for (std::size_t i = 0; i < balls.n_owned; ++i)
                if (const auto f = by_id.find(balls.id[i]); f != by_id.end())
                  {
                    balls.x[i] = f->second->x;
                    balls.v[i] = Vec2::Zero();
                  }
              sim.scale_radii([&](const Balls::Record &b, int) {
                const auto f = by_id.find(b.id);
                return f != by_id.end() ? f->second->r / b.radius : 1.0;
              });
            }
          for (int k = k0; k < 50; ++k)
            {
              hold();
              sim.cycle(200);
              progress(sim, "floaters");
              if (k >= 4 && sim.diagnostics().unbalanced_ratio < prm.ratio_tolerance)
                break;
              cursor.round = round;
              cursor.safe_point(sim, Phase::floaters, k);
            }
        }
      cursor.floaters_removed =
        prm.keep_floaters ? 0 : sim.remove_balls([&](const Balls::Record &, int contacts) {
          return contacts < prm.min_contacts;
        });
      return cursor.floaters_removed;
    }

    /**
     * keep_floaters: the floaters of the final packing (gathered, at rest, the same on every
     * rank) moved to the centre of their cage and grown until they touch it (fill_cages with
     * no extra overlap, the cage centre to 1e-10 R and a cap of twice the radius, which keeps
     * the neighbour grid local and is never reached in a jammed packing: the nearest cage ball
     * overlapped by 1e-9 R, the others of the cage within about 1e-9 R, inside any bond gap).
     * No other ball moves. A floater pinched between two balls that overlap it (its cage no
     * larger than itself) is left as it is. Returns the number grown.
     */
    long
    touch_floaters(std::vector<Balls::Record> &balls, const Container &c, int min_contacts)
    {
      const double inf = std::numeric_limits<double>::infinity();
      const auto   g   = fill_cages(balls, c, min_contacts, {}, 2.0, inf, 0.0, 1e-10);
      std::map<BallId, const Growth *> by_id;
      for (const auto &e : g)
        by_id[e.id] = &e;
      for (auto &b : balls)
        if (const auto f = by_id.find(b.id); f != by_id.end())
          {
            b.x      = f->second->x;
            b.radius = f->second->r;
          }
      return static_cast<long>(g.size());
    }

    /// Every rank gets the balls of rank 0 (gathered, sorted by id), at rest.
    std::vector<Balls::Record>
    gather_at_rest(const Simulation &sim)
    {
      std::vector<Balls::Record> balls = sim.gather_balls();
      unsigned long long         count = balls.size();
      MPI_Bcast(&count, 1, MPI_UNSIGNED_LONG_LONG, 0, sim.comm());
      balls.resize(count);
      MPI_Bcast(static_cast<void *>(balls.data()),
                static_cast<int>(count * sizeof(Balls::Record)),
                MPI_BYTE,
                0,
                sim.comm());
      for (auto &b : balls)
        {
          b.v      = Vec2::Zero();
          b.omega  = 0;
          b.theta  = 0;
          b.fixity = 0;
          b.f_ext  = Vec2::Zero();
        }
      return balls;
    }

    double
    mean_radius(const Simulation &sim)
    {
      double loc[2] = {0, double(sim.balls().n_owned)}, glob[2];
      for (std::size_t i = 0; i < sim.balls().n_owned; ++i)
        loc[0] += sim.balls().radius[i];
      MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_SUM, sim.comm());
      return glob[1] > 0 ? glob[0] / glob[1] : 0.0;
    }

    /// Radius factor by which a floater may grow beyond its radius (see eliminate_floaters).
    constexpr double floater_growth_cap = 1.25;
    /// Largest radius for the decomposition, relative to R_max: the exact-porosity factor of
    /// place_balls, the servo's scaling (a few per cent) and the floaters' growth.
    constexpr double radius_room = 1.1 * floater_growth_cap;

    /**
     * The isotropic stress installed by scaling every radius (PFC's radius-multiplier servo):
     * a uniform scaling 1 + e raises each overlap by e |d| (d the branch vector), so the mean
     * stress p rises by dp/de = (1/2A) sum_c k_n |d_c|^2 ~ N_c k_n (2 Rbar)^2 / (2A) if the
     * balls do not rearrange. Each step() applies `gain` x that Newton step (at most 0.2 %, growth
     * by 0.2 % while nothing touches). The packing relaxes part of an affine change away (near
     * jamming the relaxed response is softer, above all for one ball size), so the gain
     * adapts: x1.5 while the error keeps its sign, /2 when it flips (0.05 to 4).
     * `pressure` measures p (compression positive, Pa). Where this chunked servo fails (for
     * some seeds and sizes the frictionless packing it leaves holds p only dynamically, while
     * it keeps rearranging), finish() falls back on settle(): p measured at rest, the packing
     * jammed by growth and then unloaded quasi-statically to the target.
     */
    struct RadiusServo
    {
      Simulation               &sim;
      const SpecimenParameters &prm;
      const ContactModel       &law;
      std::function<double()>   pressure;
      Cursor                   &cursor;    ///< where the genesis is; the servo's state
      double                   &gain;      ///< cursor.gain
      std::int32_t             &last_sign; ///< cursor.last_sign
      std::vector<double>      &history;   ///< p after each chunk of install() and relax()

      RadiusServo(Simulation               &s,
                  const SpecimenParameters &p,
                  const ContactModel       &l,
                  std::function<double()>   measure,
                  Cursor                   &c)
        : sim(s)
        , prm(p)
        , law(l)
        , pressure(std::move(measure))
        , cursor(c)
        , gain(c.gain)
        , last_sign(c.last_sign)
        , history(c.history)
      {}

      /// The affine dp/de of the class comment, at the current contacts (0 if none): about an
      /// upper bound of the relaxed stiffness (the balls rearrange to lower the energy of an
      /// affine change; measured 0.6 to 1 of it on the jammed packings settle() unloads).
      double
      affine_stiffness() const
      {
        const double kn = std::visit([](const auto &l) { return l.normal_stiffness(); }, law);
        const double R  = mean_radius(sim);
        return sim.diagnostics().contacts * kn * 4 * R * R / (2 * prm.width * prm.height);
      }

      /// Whether every radius can grow by 1 + e within the decomposition's largest radius
      /// (SimulationParameters::max_radius; not reached for sensible targets).
      bool
      room_to_grow(double e) const
      {
        double rmax = 0, largest = 0;
        for (std::size_t i = 0; i < sim.balls().n_owned; ++i)
          rmax = std::max(rmax, sim.balls().radius[i]);
        MPI_Allreduce(&rmax, &largest, 1, MPI_DOUBLE, MPI_MAX, sim.comm());
        return largest * (1 + e) <= sim.parameters().max_radius / 1.01;
      }

      void
      step()
      {
        const double p    = pressure();
        const double K    = affine_stiffness();
        const int    sign = p < prm.isotropic_stress ? 1 : -1;
        gain      = sign == last_sign ? std::min(4.0, 1.5 * gain) : std::max(0.05, 0.5 * gain);
        last_sign = sign;
        double e  = 2e-3; // nothing touches: grow
        if (sim.diagnostics().contacts > 0)
          e = std::clamp(gain * (prm.isotropic_stress - p) / K, -2e-3, 2e-3);
        if (!room_to_grow(e))
          e = 0;
        sim.scale_radii(1 + e);
      }

      /// Mean p over the last n chunks (the measured p of a packing near jamming fluctuates by
      /// tens of per cent from chunk to chunk, above all with one ball size).
      double
      recent_pressure(std::size_t n) const
      {
        if (history.empty())
          return pressure();
        const std::size_t m   = std::min(n, history.size());
        double            sum = 0;
        for (std::size_t k = history.size() - m; k < history.size(); ++k)
          sum += history[k];
        return sum / m;
      }

      bool
      converged() const
      {
        return std::abs(history.back() / prm.isotropic_stress - 1) < prm.stress_tolerance &&
               std::abs(recent_pressure(5) / prm.isotropic_stress - 1) < prm.stress_tolerance &&
               sim.diagnostics().unbalanced_ratio < prm.ratio_tolerance;
      }

      /// Servo chunks of 200 steps until converged or max_steps; `phase`: which install()
      /// of the genesis this is (its safe points). A resumed genesis saved after it skips it
      /// (false: it had not converged, finish() went on to settle()).
      bool
      install(std::uint64_t                                                max_steps,
              const std::function<void(const Simulation &, const char *)> &progress,
              Phase                                                        phase)
      {
        if (cursor.past(phase))
          return false;
        cursor.resume_in(phase); // the loop's state is the servo's
        while (sim.step() < max_steps)
          {
            step();
            sim.cycle(200);
            history.push_back(pressure());
            progress(sim, "isotropic stress");
            if (converged())
              return true;
            cursor.safe_point(sim, phase, 0);
          }
        return false;
      }

      /**
       * Relaxation with the radii frozen, starting from rest (every velocity zeroed), in chunks
       * of 200 steps, until: converged (at least 5 chunks, the unbalanced-force ratio below its
       * tolerance, p of the last chunk and the mean p of the last 5 within the stress
       * tolerance: the criterion of install(), with no radius change in those chunks); at rest
       * away from the target (the ratio below its tolerance, at least 2 chunks); unjammed (p
       * below 1e-3 of the target after 5 chunks); 50 chunks; or max_steps. Returns whether
       * converged; pressure() is then the p it ended with.
       */
      bool
      relax(std::uint64_t                                                max_steps,
            const std::function<void(const Simulation &, const char *)> &progress)
      {
        const double t      = prm.isotropic_stress;
        int          chunks = 1;
        if (cursor.resume_in(Phase::settle_relax))
          chunks = static_cast<int>(cursor.loop) + 1;
        else
          for (std::size_t i = 0; i < sim.balls().n_owned; ++i)
            sim.balls().v[i] = Vec2::Zero();
        for (; chunks <= 50 && sim.step() < max_steps; ++chunks)
          {
            sim.cycle(200);
            progress(sim, "isotropic stress at rest");
            history.push_back(pressure());
            if (chunks >= 5 && converged()) // its last 5 chunks all this relaxation's
              return true;
            const bool rest   = sim.diagnostics().unbalanced_ratio < prm.ratio_tolerance;
            const bool within = std::abs(history.back() / t - 1) < prm.stress_tolerance;
            if ((rest && !within && chunks >= 2) || (chunks >= 5 && history.back() < 1e-3 * t))
              return false;
            cursor.safe_point(sim, Phase::settle_relax, chunks);
          }
        return false;
      }

      /**
       * The fallback of finish(), for a packing the chunked servo holds only dynamically: with
       * the radii frozen such a frictionless packing unjams (p relaxes to 1e-8..1e-4 of the
       * target) while it keeps rearranging, and gain-1 affine Newton steps do not jam it again
       * (the affine K is far too stiff for an unjammed packing). So the stress is installed on
       * a packing at rest, each trial ending in relax():
       * - unjammed (p at rest below 5 % of the target): the radii grow by a factor 1 + e, e
       *   doubling from trial to trial from the affine strain of the target, t / K (the
       *   failing cases jam at radii about 1 % larger than the servo left them);
       * - above 1 + tol/2 of the target but not yet at rest: relaxed on (jammed only once at
       *   rest);
       * - above it at rest: unloaded quasi-statically, the radii shrunk in chunks of
       *   200 steps by at most 10 % of the current p (through the affine K, which shrinks them
       *   less than that), so that the contact network follows instead of coming apart,
       *   down to 1 + tol/2 of the target (from above: at this stress, d/R ~ 3e-6, the
       *   packing is marginal and creeps down at rest; so do the specimens install() accepts);
       * - between 5 % of the target and 1 + tol/2 of it, not converged: grown by the affine
       *   Newton step towards 1 + tol/2 (an undershoot, the relaxed response being softer).
       * A trial that unjams starts the growth again, at least back to the radii it was last
       * jammed at. Returns whether converged (relax()) before max_steps; false also if the
       * radii would outgrow the decomposition (SimulationParameters::max_radius).
       */
      bool
      settle(std::uint64_t                                                max_steps,
             const std::function<void(const Simulation &, const char *)> &progress)
      {
        const double t   = prm.isotropic_stress;
        const double aim = t * (1 + 0.5 * prm.stress_tolerance);
        // The growth step, the radius factor since the start and at the last jam (cursor:
        // kept by the checkpoints).
        double &up = cursor.up, &s = cursor.scale, &s_jammed = cursor.scale_jammed;
        // A resumed genesis saved in the unloading continues it; saved in a relax(), relax()
        // continues.
        bool unloading = cursor.resume_in(Phase::settle_unload);
        bool done      = false;
        if (!unloading)
          {
            if (!cursor.resuming)
              {
                const double k0 = affine_stiffness();
                up       = k0 > 0 ? t / k0 : 2e-3; // no contact left: the servo's growth step
                s        = 1;
                s_jammed = 0;
              }
            done = relax(max_steps, progress);
          }
        while (!done && sim.step() < max_steps)
          {
            if (!unloading)
              {
                const double p  = pressure();
                const double ka = affine_stiffness();
                if (p < 0.05 * t)
                  {
                    if (s_jammed > 0)
                      up = std::max(up, s_jammed / s - 1), s_jammed = 0;
                    if (!room_to_grow(up))
                      return false;
                    sim.scale_radii(1 + up);
                    s *= 1 + up;
                    up *= 2;
                  }
                else if (p > aim && sim.diagnostics().unbalanced_ratio < prm.ratio_tolerance)
                  {
                    s_jammed  = s;
                    up        = t / ka;
                    unloading = true;
                  }
                else if (p <= aim)
                  {
                    s_jammed       = s;
                    up             = t / ka;
                    const double e = (aim - p) / ka;
                    sim.scale_radii(1 + e);
                    s *= 1 + e;
                  }
              }
            // The quasi-static unloading (pressure() is a function of the state: its first
            // q is the p above, or the p after the chunk a resumed genesis was saved at).
            for (double q = unloading ? pressure() : 0;
                 unloading && q > aim && sim.step() < max_steps;
                 q = pressure())
              {
                const double e = -std::min(0.1 * q, q - aim) / affine_stiffness();
                sim.scale_radii(1 + e);
                s *= 1 + e;
                sim.cycle(200);
                progress(sim, "isotropic stress at rest");
                cursor.safe_point(sim, Phase::settle_unload, 0);
              }
            unloading = false;
            done      = relax(max_steps, progress);
          }
        return done;
      }

      /// install(), then: close enough (the mean over the last 10 chunks within twice the
      /// stress tolerance, whatever the unbalanced-force ratio) is accepted with a warning, the
      /// bonds lock the packing in any case; farther off, settle() gets as many steps again
      /// as install() had, and if the packing is not at rest at the target by then, an error
      /// with the p it ended with.
      void
      finish(std::uint64_t                                                extra_steps,
             const std::function<void(const Simulation &, const char *)> &progress,
             const std::string                                           &what)
      {
        // install() up to extra_steps more steps (its bounds kept by the checkpoints).
        if (!cursor.resuming)
          {
            cursor.finish_start = sim.step();
            cursor.finish_max   = sim.step() + extra_steps;
          }
        const std::uint64_t start = cursor.finish_start, max_steps = cursor.finish_max;
        // Saved in settle(): install() had not converged and was too far off.
        const bool settling = cursor.past(Phase::finish_install);
        double     off      = 0;
        if (!settling)
          {
            if (install(max_steps, progress, Phase::finish_install))
              return;
            off = std::abs(recent_pressure(10) / prm.isotropic_stress - 1);
          }
        if (settling || off > 2 * prm.stress_tolerance)
          {
            if (settle(max_steps + (max_steps - start), progress))
              return;
            off = std::abs(pressure() / prm.isotropic_stress - 1);
            throw std::runtime_error(
              what + ": the mean stress is still " + std::to_string(100 * off) +
              " % off the isotropic stress after " + std::to_string(sim.step()) +
              " steps (raise Specimen/maximum steps or Specimen/stress "
              "tolerance)");
          }
        int rank;
        MPI_Comm_rank(sim.comm(), &rank);
        if (rank == 0)
          std::printf("%s: warning: stopped with the unbalanced-force ratio %.3g and the mean "
                      "stress within %.2g %% of the target\n",
                      what.c_str(),
                      sim.diagnostics().unbalanced_ratio,
                      100 * off);
      }
    };
  } // namespace

  Specimen
  make_specimen(MPI_Comm                                                     comm,
                const SpecimenParameters                                    &prm,
                SimulationParameters                                         sim_prm,
                ContactModel                                                 ball_law,
                ContactModel                                                 wall_law,
                const std::function<void(const Simulation &, const char *)> &progress,
                const GenesisCheckpoints                                    *checkpoints)
  {
    check_parameters(prm);
    const long   n = ball_count(prm);
    const Vec2   lo(0, 0), hi(prm.width, prm.height);
    const double initial = 0.5; // radius factor of the initial cloud
    set_friction(ball_law, 0.0);
    set_friction(wall_law, 0.0);
    sim_prm.max_radius    = radius_room * prm.rmax;
    sim_prm.local_damping = 0.7;
    sim_prm.gravity       = Vec2::Zero();
    sim_prm.time_step     = 0;
    Domain       domain;
    const double margin = 0.25 * std::max(prm.width, prm.height);
    domain.lo           = lo - Vec2(margin, margin);
    domain.hi           = hi + Vec2(margin, margin);
    Simulation sim(comm, domain, sim_prm, ball_law, wall_law);
    Cursor     cursor(checkpoints);
    start(sim, prm, n, initial, false, cursor, [&] {
      for (const auto &w : container(lo, hi))
        sim.add_wall(w);
    });
    expand(sim, initial, progress, cursor);
    // Isotropic stress by scaling the radii with the walls fixed (Potyondy & Cundall 2004,
    // step 2), on the mean of the four wall stresses. Still frictionless: a dense packing.
    const auto  &walls = sim.walls();
    const double W = prm.width, H = prm.height;
    auto         wall_stress = [&] {
      return 0.5 * ((walls[0].normal_force() + walls[2].normal_force()) / (2 * H) +
                    (walls[1].normal_force() + walls[3].normal_force()) / (2 * W));
    };
    RadiusServo servo(sim, prm, ball_law, wall_stress, cursor);
    servo.install(prm.max_steps, progress, Phase::install);

    Specimen out;
    out.floaters_removed = eliminate_floaters(
      sim,
      prm,
      [&] {
        return Container{lo, hi, false};
      },
      floater_growth_cap,
      [&] { servo.step(); },
      progress,
      cursor);
    // Removing the last floaters unloads the packing a little: the stress again.
    servo.finish(prm.max_steps / 2, progress, "specimen genesis");
    out.balls = gather_at_rest(sim);
    if (prm.keep_floaters)
      out.floaters_grown = touch_floaters(out.balls, Container{lo, hi, false}, prm.min_contacts);
    out.lo       = lo;
    out.hi       = hi;
    out.porosity = porosity(out.balls, out.lo, out.hi);
    out.interior_porosity =
      porosity_in(out.balls, out.lo + 0.1 * (out.hi - out.lo), out.hi - 0.1 * (out.hi - out.lo));
    out.mean_stress = wall_stress();
    out.steps       = sim.step();
    return out;
  }

  namespace
  {
    /// Mean stress -tr(sigma)/2 (compression positive) of a doubly periodic cell, Love-Weber
    /// over every contact: the box of average_stress is widened by a ball diameter so that the
    /// contact points just outside the cell (pairs across its faces) are counted, once each.
    double
    cell_mean_stress(const Simulation &sim, const Vec2 &lo, const Vec2 &hi, double rmax)
    {
      const Vec2            m(2 * rmax, 2 * rmax);
      const Eigen::Matrix2d s    = sim.average_stress(lo - m, hi + m);
      const Vec2            L    = hi - lo;
      const double          wide = (L.x() + 2 * m.x()) * (L.y() + 2 * m.y());
      return -0.5 * s.trace() * wide / (L.x() * L.y());
    }
  } // namespace

  Specimen
  make_periodic_specimen(MPI_Comm                                                     comm,
                         const SpecimenParameters                                    &prm,
                         SimulationParameters                                         sim_prm,
                         ContactModel                                                 ball_law,
                         const std::function<void(const Simulation &, const char *)> &progress,
                         const GenesisCheckpoints                                    *checkpoints)
  {
    check_parameters(prm);
    const long   n = ball_count(prm);
    const Vec2   lo(0, 0), hi(prm.width, prm.height);
    const double initial = 0.5;
    set_friction(ball_law, 0.0);
    sim_prm.max_radius    = radius_room * prm.rmax;
    sim_prm.local_damping = 0.7;
    sim_prm.gravity       = Vec2::Zero();
    sim_prm.time_step     = 0;
    Domain domain;
    domain.lo       = lo;
    domain.hi       = hi;
    domain.periodic = {{true, true}};
    Simulation sim(comm, domain, sim_prm, ball_law, ball_law);
    Cursor     cursor(checkpoints);
    start(sim, prm, n, initial, true, cursor, [] {});
    expand(sim, initial, progress, cursor);

    auto        pressure = [&] { return cell_mean_stress(sim, lo, hi, sim_prm.max_radius); };
    RadiusServo servo(sim, prm, ball_law, pressure, cursor);
    servo.install(prm.max_steps, progress, Phase::install);
    Specimen out;
    out.floaters_removed = eliminate_floaters(
      sim,
      prm,
      [&] {
        return Container{lo, hi, true};
      },
      floater_growth_cap,
      [&] { servo.step(); },
      progress,
      cursor);
    servo.finish(prm.max_steps / 2, progress, "periodic specimen genesis");
    const double p = pressure();
    out.balls      = gather_at_rest(sim);
    if (prm.keep_floaters)
      out.floaters_grown = touch_floaters(out.balls, Container{lo, hi, true}, prm.min_contacts);
    // Positions into the cell [lo, hi) (a ball may have drifted past a face since the last
    // rebuild wrapped it).
    for (auto &b : out.balls)
      for (int d = 0; d < 2; ++d)
        {
          const double L = hi[d] - lo[d];
          b.x[d] -= L * std::floor((b.x[d] - lo[d]) / L);
          if (b.x[d] >= hi[d])
            b.x[d] = lo[d];
        }
    out.lo                = lo;
    out.hi                = hi;
    out.porosity          = porosity(out.balls, lo, hi);
    out.interior_porosity = out.porosity; // no walls: the cell is all interior
    out.steps             = sim.step();
    out.mean_stress       = p;
    return out;
  }

  std::vector<Balls::Record>
  tile_specimen(const Specimen                          &cell,
                const Vec2                              &lo,
                const Vec2                              &hi,
                const std::function<bool(const Vec2 &)> &keep)
  {
    const Vec2 L = cell.hi - cell.lo;
    if (!(L.x() > 0 && L.y() > 0))
      throw InputError("Specimen: the periodic cell has no extent");
    if (!(hi.x() > lo.x() && hi.y() > lo.y()))
      throw InputError("Specimen: the region to tile is empty");
    const long ix0 = long(std::floor((lo.x() - cell.lo.x()) / L.x())) - 1;
    const long ix1 = long(std::ceil((hi.x() - cell.lo.x()) / L.x())) + 1;
    const long iy0 = long(std::floor((lo.y() - cell.lo.y()) / L.y())) - 1;
    const long iy1 = long(std::ceil((hi.y() - cell.lo.y()) / L.y())) + 1;
    if (double(ix1 - ix0) * double(iy1 - iy0) * double(cell.balls.size()) > 4e8)
      throw InputError("Specimen: the tiled region would hold more than 4e8 balls");
    // The cell's balls in id order, so that the numbering does not depend on how they came.
    std::vector<const Balls::Record *> sorted;
    for (const auto &b : cell.balls)
      sorted.push_back(&b);
    std::sort(sorted.begin(), sorted.end(), [](const Balls::Record *a, const Balls::Record *b) {
      return a->id < b->id;
    });
    // Copies row by row (y, then x), inside a copy by cell id: ids 0..n-1 in that order.
    std::vector<Balls::Record> out;
    for (long iy = iy0; iy <= iy1; ++iy)
      for (long ix = ix0; ix <= ix1; ++ix)
        {
          const Vec2 shift(ix * L.x(), iy * L.y());
          for (const Balls::Record *b : sorted)
            {
              const Vec2 x = b->x + shift;
              if (x.x() < lo.x() || x.x() >= hi.x() || x.y() < lo.y() || x.y() >= hi.y())
                continue;
              if (keep && !keep(x))
                continue;
              Balls::Record r = *b;
              r.x             = x;
              r.v             = Vec2::Zero();
              r.omega         = 0;
              r.theta         = 0;
              r.fixity        = 0;
              r.f_ext         = Vec2::Zero();
              r.id            = static_cast<BallId>(out.size());
              out.push_back(r);
            }
        }
    return out;
  }

  void
  save_specimen(const std::string &path, const Specimen &s, MPI_Comm comm)
  {
    int rank;
    MPI_Comm_rank(comm, &rank);
    if (rank != 0)
      return;
    const std::string tmp = path + ".tmp";
    FILE             *f   = std::fopen(tmp.c_str(), "w");
    if (!f)
      throw InputError("Specimen/save to: cannot write " + path);
    std::fprintf(f,
                 "# cairn specimen\n# box %.17g %.17g %.17g %.17g\n",
                 s.lo.x(),
                 s.lo.y(),
                 s.hi.x(),
                 s.hi.y());
    std::fprintf(f, "id,x,y,radius,mass,inertia\n");
    for (const auto &b : s.balls)
      std::fprintf(f,
                   "%lld,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                   static_cast<long long>(b.id),
                   b.x.x(),
                   b.x.y(),
                   b.radius,
                   b.mass,
                   b.inertia);
    // Checked: a full disk must not leave a truncated specimen behind. Rank 0 only:
    // the driver stops the other ranks (cases/driver/driver.cc, agree_on_failure).
    const bool failed = std::fflush(f) != 0 || std::ferror(f);
    if (std::fclose(f) != 0 || failed)
      {
        std::remove(tmp.c_str());
        throw std::runtime_error("Specimen/save to: cannot write " + path +
                                 " (the disk is full or the file system failed)");
      }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("Specimen/save to: cannot rename " + tmp + " to " + path);
  }

  Specimen
  load_specimen(const std::string &path)
  {
    std::ifstream in(path);
    if (!in)
      throw InputError("Specimen/load from: cannot open " + path);
    Specimen    s;
    std::string line;
    bool        box = false;
    while (std::getline(in, line))
      {
        if (line.rfind("# box", 0) == 0)
          {
            std::istringstream l(line.substr(5));
            l >> s.lo.x() >> s.lo.y() >> s.hi.x() >> s.hi.y();
            box = !l.fail();
            continue;
          }
        if (line.empty() || line[0] == '#' || line[0] == 'i')
          continue;
        Balls::Record b;
        long long     id;
        if (std::sscanf(line.c_str(),
                        "%lld,%lf,%lf,%lf,%lf,%lf",
                        &id,
                        &b.x.x(),
                        &b.x.y(),
                        &b.radius,
                        &b.mass,
                        &b.inertia) != 6)
          throw InputError("Specimen/load from: " + path + ": cannot read line \"" + line + "\"");
        b.id = id;
        s.balls.push_back(b);
      }
    if (!box || s.balls.empty())
      throw InputError("Specimen/load from: " + path + " is not a cairn specimen file");
    // Every value a hand-edited or corrupt file can get wrong: one line naming the
    // ball.
    auto num = [](double v) {
      std::ostringstream o;
      o << v;
      return o.str();
    };
    if (!(std::isfinite(s.lo.x()) && std::isfinite(s.lo.y()) && std::isfinite(s.hi.x()) &&
          std::isfinite(s.hi.y()) && s.hi.x() > s.lo.x() && s.hi.y() > s.lo.y()))
      throw InputError("Specimen/load from: " + path + ": the box must be finite with hi > lo");
    for (const auto &b : s.balls)
      {
        const std::string ball = "Specimen/load from: " + path + ": ball " + std::to_string(b.id);
        if (!(std::isfinite(b.radius) && b.radius > 0))
          throw InputError(ball + " has radius " + num(b.radius) + ", must be positive");
        if (!(std::isfinite(b.mass) && b.mass > 0))
          throw InputError(ball + " has mass " + num(b.mass) + ", must be positive");
        if (!(std::isfinite(b.inertia) && b.inertia > 0))
          throw InputError(ball + " has moment of inertia " + num(b.inertia) +
                           ", must be positive");
        if (!(b.x.x() >= s.lo.x() && b.x.x() <= s.hi.x() && b.x.y() >= s.lo.y() &&
              b.x.y() <= s.hi.y()))
          throw InputError(ball + " at (" + num(b.x.x()) + ", " + num(b.x.y()) +
                           ") is outside the box [" + num(s.lo.x()) + ", " + num(s.hi.x()) +
                           "] x [" + num(s.lo.y()) + ", " + num(s.hi.y()) + "]");
      }
    s.porosity = porosity(s.balls, s.lo, s.hi);
    return s;
  }
} // namespace cairn::dem
