// Size contrast: fines between large balls, radius ratio 10 in one packing.
// Large balls (radius R) sit on a periodic hexagonal lattice; each triangular void holds one
// fine of radius r = R/ratio (two per large ball) at its centre, slightly perturbed. The
// spacing s = sqrt(3) (R + r - d) makes every fine overlap the three large balls of its cage
// by d (the void's inscribed radius s/sqrt(3) - R is r - d), so the packing is dense: each
// large ball touches its 6 large neighbours (overlap 2R - s, 10 % of R at ratio 10) and 6
// fines. Random velocities make the fines rattle: fine contacts open and close all the time,
// and the fines (1/ratio^2 of the large mass) set the step.
//
// Reference: brute force. At every history record the touching ball-ball contacts are
// recounted over all pairs (O(N^2), minimum image on both periodic axes) at the positions the
// engine's last force loop used, x_n = x_{n+1} - v_{n+1/2} dt, and compared with the number of
// touching contacts the engine found in its Verlet list (Diagnostics::contacts).
// Cost: ns per ball-step and per contact-step of the force loop and integration, to set
// against the monodisperse lattice benchmark (cases/bench/lattice.prm).
#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "common.h"
#include "dem/error.h"

namespace cairn
{
  namespace
  {
    class HardSizeContrastScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        DemDefaults d;
        d.normal_stiffness = 4e10;
        d.shear_stiffness  = 2e10;
        d.friction         = 0.5;
        d.local_damping    = 0.0;
        declare_dem_parameters(prm, d);
        prm.enter_subsection("Size contrast");
        prm.declare_entry("large balls",
                          "400",
                          dealii::Patterns::Integer(4),
                          "Target number of large balls (the lattice is the nearest nx x ny, "
                          "ny even); two fines per large ball.");
        prm.declare_entry("radius", "0.2", dealii::Patterns::Double(), "Large radius R (m).");
        prm.declare_entry("radius ratio",
                          "10",
                          dealii::Patterns::Double(),
                          "R / fine radius; above 6.46 a fine fits its void.");
        prm.declare_entry("spacing",
                          "0",
                          dealii::Patterns::Double(),
                          "Distance between neighbouring large balls (m); 0 = sqrt(3) (R + r - "
                          "fine overlap).");
        prm.declare_entry("fine overlap",
                          "1e-4",
                          dealii::Patterns::Double(),
                          "Overlap of a fine at its void's centre with each of its three large "
                          "balls (m), for the automatic spacing; negative = a gap, the fines "
                          "rattle in their cages.");
        prm.declare_entry("perturbation",
                          "1e-4",
                          dealii::Patterns::Double(),
                          "Fines are placed at the void centres +- this in x and y (m).");
        prm.declare_entry("fine speed",
                          "40",
                          dealii::Patterns::Double(),
                          "Uniform random velocity components of the fines, +- this (m/s).");
        prm.declare_entry("large speed",
                          "0.5",
                          dealii::Patterns::Double(),
                          "Uniform random velocity components of the large balls (m/s).");
        prm.declare_entry("density", "2700", dealii::Patterns::Double(), "kg/m^3");
        prm.declare_entry("steps", "3000", dealii::Patterns::Integer(1), "Steps to run.");
        prm.declare_entry("brute force check",
                          "true",
                          dealii::Patterns::Bool(),
                          "Recount the contacts over all pairs at every history record "
                          "(O(N^2): for small cases; off for the cost benchmark).");
        prm.declare_entry("seed", "3", dealii::Patterns::Integer(0), "Random seed.");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        prm.enter_subsection("Size contrast");
        n_large_      = prm.get_integer("large balls");
        radius_       = prm.get_double("radius");
        ratio_        = prm.get_double("radius ratio");
        spacing_      = prm.get_double("spacing");
        pert_         = prm.get_double("perturbation");
        fine_overlap_ = prm.get_double("fine overlap");
        v_fine_       = prm.get_double("fine speed");
        v_large_      = prm.get_double("large speed");
        rho_          = prm.get_double("density");
        steps_        = prm.get_integer("steps");
        brute_        = prm.get_bool("brute force check");
        seed_         = prm.get_integer("seed");
        prm.leave_subsection();
        require_positive("Size contrast/radius", radius_);
        require_non_negative("Size contrast/spacing", spacing_);
        require_positive("Size contrast/density", rho_);
        require_non_negative("Size contrast/perturbation", pert_);
        require_non_negative("Size contrast/fine speed", v_fine_);
        require_non_negative("Size contrast/large speed", v_large_);
        if (!(ratio_ >= 1))
          throw InputError("Size contrast/radius ratio: must be at least 1, got " +
                           std::to_string(ratio_));
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        const bool   root = dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0;
        const double rf   = radius_ / ratio_;
        const double s  = spacing_ > 0 ? spacing_ : std::sqrt(3.0) * (radius_ + rf - fine_overlap_);
        const double h  = s * std::sqrt(3.0) / 2;
        const long   nx = std::max(3L, std::lround(std::sqrt(n_large_ * std::sqrt(3.0) / 2)));
        const long   ny = std::max(4L, 2 * std::lround(0.5 * n_large_ / nx));
        dem::Domain  domain;
        domain.lo       = dem::Vec2::Zero();
        domain.hi       = dem::Vec2(nx * s, ny * h);
        domain.periodic = {{true, true}};
        dem::Simulation sim(ctx.comm, domain, dem_.sim, dem_.ball_law, dem_.wall_law);
        add_packing(sim, domain, s, h, nx, ny);
        sim.setup();
        const long n = sim.total_balls();
        ctx.pcout << "hard_size_contrast: " << n << " balls (" << nx * ny
                  << " large R = " << radius_ << " m, " << 2 * nx * ny << " fines R = " << rf
                  << " m), dt = " << sim.time_step() << " s (critical " << sim.critical_time_step()
                  << " s), spacing " << s << " m, skin " << sim.skin() << " m, " << steps_
                  << " steps" << std::endl;

        CsvWriter     history(ctx.output_dir / "history.csv",
                          {"step",
                               "t",
                               "contacts_engine",
                               "contacts_brute_force",
                               "fine_large",
                               "fine_fine",
                               "large_large",
                               "list_builds"},
                          ctx.comm);
        Progress      progress(ctx.comm, dem_.progress_interval_s);
        const double  W = domain.hi.x(), H = domain.hi.y();
        long          records = 0, mismatched = 0, max_mismatch = 0, fine_large_total = 0;
        double        contact_steps = 0, loop_s = 0;
        long          last_engine = 0, last_brute = -1;
        std::uint64_t done = 0;
        while (done < steps_)
          {
            const std::uint64_t k  = std::min<std::uint64_t>(dem_.history_interval, steps_ - done);
            const auto          t0 = std::chrono::steady_clock::now();
            sim.cycle(k);
            loop_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            done += k;
            const long engine = sim.diagnostics().contacts;
            contact_steps += double(engine) * k;
            long counts[4] = {-1, 0, 0, 0}; // total, fine-large, fine-fine, large-large
            if (brute_)
              {
                const auto   all = sim.gather_balls();
                const double dt  = sim.time_step();
                if (root)
                  count_pairs(all, dt, W, H, counts);
                MPI_Bcast(counts, 4, MPI_LONG, 0, ctx.comm);
                ++records;
                const long miss = std::abs(counts[0] - engine);
                mismatched += miss > 0;
                max_mismatch = std::max(max_mismatch, miss);
                fine_large_total += counts[1];
              }
            last_engine = engine;
            last_brute  = counts[0];
            history.row({double(sim.step()),
                         sim.time(),
                         double(engine),
                         double(counts[0]),
                         double(counts[1]),
                         double(counts[2]),
                         double(counts[3]),
                         double(sim.rebuilds())});
            progress.update(sim, double(done) / steps_);
          }
        const double ns_ball    = loop_s / (double(n) * steps_) * 1e9;
        const double ns_contact = contact_steps > 0 ? loop_s / contact_steps * 1e9 : 0;
        ctx.pcout << "hard_size_contrast: " << last_engine << " contacts (brute force "
                  << last_brute << "), " << mismatched << " of " << records << " records differ; "
                  << ns_ball << " ns per ball-step, " << ns_contact << " ns per contact-step, "
                  << sim.rebuilds() << " list builds" << std::endl;
        summary.set("balls", n);
        summary.set("large_balls", nx * ny);
        summary.set("fines", 2 * nx * ny);
        summary.set("radius_ratio", ratio_);
        summary.set("steps", steps_);
        summary.set("time_step_s", sim.time_step());
        summary.set("critical_time_step_s", sim.critical_time_step());
        summary.set("skin_m", sim.skin());
        summary.set("list_builds", static_cast<long>(sim.rebuilds()));
        summary.set("contacts_final", last_engine);
        summary.set("contacts_brute_force_final", last_brute);
        summary.set("records_checked", records);
        summary.set("records_mismatched", mismatched);
        summary.set("max_mismatch", max_mismatch);
        summary.set("mean_fine_large_contacts",
                    records > 0 ? double(fine_large_total) / records : 0.0);
        summary.set("mean_contacts", contact_steps / steps_);
        summary.set("loop_wall_s", loop_s);
        summary.set("ns_per_ball_step", ns_ball);
        summary.set("ns_per_contact_step", ns_contact);
        summary.set("ranks", static_cast<long>(sim.decomposition().n_ranks()));
      }

    private:
      /// The large balls on a periodic hexagonal lattice of spacing s (nx x ny), each with
      /// its two fines at the centroids of the triangles it starts, slightly perturbed.
      void
      add_packing(dem::Simulation   &sim,
                  const dem::Domain &domain,
                  double             s,
                  double             h,
                  long               nx,
                  long               ny) const
      {
        const double rf = radius_ / ratio_;
        Random       rng(seed_);
        dem::BallId  id = 0;
        for (long r = 0; r < ny; ++r)
          for (long c = 0; c < nx; ++c)
            {
              const dem::Vec2 p((c + 0.25 + 0.5 * (r % 2)) * s, (r + 0.5) * h);
              auto            L = dem::Simulation::make_ball(id++, p, radius_, rho_);
              L.v = dem::Vec2(rng.uniform(-v_large_, v_large_), rng.uniform(-v_large_, v_large_));
              sim.add_ball(L);
              // The centroids of the up and down triangles (p, p + a1, p + a2) and
              // (p + a1, p + a2, p + a1 + a2), a1 = (s, 0), a2 = (s/2, h).
              for (const dem::Vec2 &off : {dem::Vec2(0.5 * s, h / 3), dem::Vec2(s, 2 * h / 3)})
                {
                  dem::Vec2 q =
                    p + off + dem::Vec2(rng.uniform(-pert_, pert_), rng.uniform(-pert_, pert_));
                  q.x() -= domain.hi.x() * std::floor(q.x() / domain.hi.x());
                  q.y() -= domain.hi.y() * std::floor(q.y() / domain.hi.y());
                  auto f = dem::Simulation::make_ball(id++, q, rf, rho_);
                  f.v = dem::Vec2(rng.uniform(-v_fine_, v_fine_), rng.uniform(-v_fine_, v_fine_));
                  sim.add_ball(f);
                }
            }
      }

      /// The touching pairs counted by brute force at the positions the last force loop saw
      /// (minimum image in the W x H periodic box): counts = {total, fine-large, fine-fine,
      /// large-large}.
      void
      count_pairs(const std::vector<dem::Balls::Record> &all,
                  double                                 dt,
                  double                                 W,
                  double                                 H,
                  long (&counts)[4]) const
      {
        std::vector<dem::Vec2> x(all.size());
        for (std::size_t i = 0; i < all.size(); ++i)
          x[i] = all[i].x - all[i].v * dt; // where the last force loop saw them
        counts[0] = 0;
        for (std::size_t i = 0; i < all.size(); ++i)
          for (std::size_t j = i + 1; j < all.size(); ++j)
            {
              dem::Vec2 d = x[j] - x[i];
              d.x() -= W * std::round(d.x() / W);
              d.y() -= H * std::round(d.y() / H);
              const double rs = all[i].radius + all[j].radius;
              if (d.squaredNorm() < rs * rs)
                {
                  ++counts[0];
                  const int fines = (all[i].radius < radius_) + (all[j].radius < radius_);
                  ++counts[fines == 1 ? 1 : (fines == 2 ? 2 : 3)];
                }
            }
      }

      DemConfig dem_;
      long      n_large_ = 0;
      double    radius_ = 0, ratio_ = 0, spacing_ = 0, pert_ = 0, fine_overlap_ = 0, v_fine_ = 0,
             v_large_ = 0, rho_ = 0;
      std::uint64_t steps_ = 0, seed_ = 0;
      bool          brute_ = true;
    };
  } // namespace

  namespace
  {
    const SceneRegistration registration("hard_size_contrast",
                                         "radius ratio 10 packing: engine contacts = brute force",
                                         make_scene<HardSizeContrastScene>);
  } // namespace
} // namespace cairn
