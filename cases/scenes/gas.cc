// A dense, colliding assembly in a periodic box: polydisperse balls on a
// jittered grid at a high packing fraction with random velocities, frictional, undamped, so that
// contacts open, close and slide all the time and balls cross rank boundaries. Written to
// balls.csv with full precision: the 1- and 2-rank runs are compared ball by ball.
#include <deal.II/base/mpi.h>

#include <cmath>
#include <cstdio>

#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "common.h"
#include "dem/error.h"

namespace cairn
{
  namespace
  {
    class GasScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        DemDefaults d;
        d.normal_stiffness = 1e7;
        d.shear_stiffness  = 5e6;
        d.friction         = 0.3;
        d.local_damping    = 0;
        declare_dem_parameters(prm, d);
        prm.enter_subsection("Gas");
        prm.declare_entry("columns", "60", dealii::Patterns::Integer(4), "");
        prm.declare_entry("rows", "40", dealii::Patterns::Integer(4), "");
        prm.declare_entry("minimum radius", "0.04", dealii::Patterns::Double(), "m");
        prm.declare_entry("maximum radius", "0.05", dealii::Patterns::Double(), "m");
        prm.declare_entry("cell",
                          "0.1",
                          dealii::Patterns::Double(),
                          "Grid cell size (m); one ball per cell.");
        prm.declare_entry("speed",
                          "2",
                          dealii::Patterns::Double(),
                          "Random velocity components in +- this (m/s).");
        prm.declare_entry("density", "2650", dealii::Patterns::Double(), "kg/m^3");
        prm.declare_entry("steps", "10000", dealii::Patterns::Integer(0), "");
        prm.declare_entry("seed", "3", dealii::Patterns::Integer(0), "");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        prm.enter_subsection("Gas");
        cols_  = prm.get_integer("columns");
        rows_  = prm.get_integer("rows");
        rmin_  = prm.get_double("minimum radius");
        rmax_  = prm.get_double("maximum radius");
        cell_  = prm.get_double("cell");
        speed_ = prm.get_double("speed");
        rho_   = prm.get_double("density");
        steps_ = prm.get_integer("steps");
        seed_  = prm.get_integer("seed");
        prm.leave_subsection();
        require_positive("Gas/minimum radius", rmin_);
        require_positive("Gas/maximum radius", rmax_);
        require_positive("Gas/cell", cell_);
        require_positive("Gas/density", rho_);
        require_non_negative("Gas/speed", speed_);
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        dem::Domain domain;
        domain.lo       = dem::Vec2::Zero();
        domain.hi       = dem::Vec2(cols_ * cell_, rows_ * cell_);
        domain.periodic = {{true, true}};
        dem::Simulation sim(ctx.comm, domain, dem_.sim, dem_.ball_law, dem_.wall_law);
        Random          rng(seed_);
        for (long r = 0; r < rows_; ++r)
          for (long c = 0; c < cols_; ++c)
            {
              const double    R = rng.uniform(rmin_, rmax_);
              const double    j = std::max(0.0, 0.5 * (cell_ - 2 * R));
              const dem::Vec2 p((c + 0.5) * cell_ + rng.uniform(-j, j),
                                (r + 0.5) * cell_ + rng.uniform(-j, j));
              // Ids in a scrambled order, so that no code path can rely on id = position.
              auto b  = dem::Simulation::make_ball((r * cols_ + c) * 7919 % 1000003, p, R, rho_);
              b.v     = dem::Vec2(rng.uniform(-speed_, speed_), rng.uniform(-speed_, speed_));
              b.omega = rng.uniform(-speed_, speed_) / R;
              sim.add_ball(b);
            }
        if (long(rows_) * cols_ >= 1000003)
          throw InputError("Gas/rows: at most 1000002 balls (rows x columns)");
        sim.setup();
        Progress      progress(ctx.comm, dem_.progress_interval_s);
        std::uint64_t done         = 0;
        long          max_contacts = 0;
        while (done < steps_)
          {
            const std::uint64_t k = std::min<std::uint64_t>(dem_.history_interval, steps_ - done);
            sim.cycle(k);
            done += k;
            max_contacts = std::max(max_contacts, sim.diagnostics().contacts);
            progress.update(sim, double(done) / steps_);
          }
        const auto all = sim.gather_balls();
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          {
            FILE *f = std::fopen((ctx.output_dir / "balls.csv").c_str(), "w");
            if (!f)
              throw std::runtime_error("cannot write balls.csv");
            std::fprintf(f, "id,x,y,vx,vy,omega\n");
            for (const auto &b : all)
              std::fprintf(f,
                           "%lld,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                           static_cast<long long>(b.id),
                           b.x.x(),
                           b.x.y(),
                           b.v.x(),
                           b.v.y(),
                           b.omega);
            std::fclose(f);
          }
        summary.set("balls", sim.total_balls());
        summary.set("steps", steps_);
        summary.set("time_step_s", sim.time_step());
        summary.set("contacts", sim.diagnostics().contacts);
        summary.set("max_contacts", max_contacts);
        summary.set("list_builds", static_cast<long>(sim.rebuilds()));
        summary.set("kinetic_energy_J", sim.diagnostics().kinetic_energy);
      }

    private:
      DemConfig     dem_;
      long          cols_ = 0, rows_ = 0;
      double        rmin_ = 0, rmax_ = 0, cell_ = 0, speed_ = 0, rho_ = 0;
      std::uint64_t steps_ = 0, seed_ = 0;
    };
  } // namespace

  namespace
  {
    const SceneRegistration
      registration("gas",
                   "dense colliding assembly in a periodic box (rank-count independence)",
                   make_scene<GasScene>);
  } // namespace
} // namespace cairn
