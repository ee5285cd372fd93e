// Gravity deposition: balls with radii uniform in [R_min, R_max] fall from a
// loose grid onto a floor wall in a box that is periodic in x, with local damping, until the
// unbalanced-force ratio is below a tolerance. Reference: at static equilibrium the floor
// carries the whole weight, sum m_i g (the periodic sides carry none; no side-wall friction),
// plus the force of the servo-controlled top wall if there is one (Deposition/top stress).
#include <deal.II/base/mpi.h>

#include <cmath>

#include "cases/driver/checkpoint.h"
#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "common.h"
#include "dem/error.h"

namespace cairn
{
  namespace
  {
    /// The scene's state between the phases, and what a checkpoint keeps of it.
    struct DepositionState
    {
      double              weight = 0;        ///< sum m_i g (N per unit thickness)
      std::vector<double> steps, ratios;     ///< the unbalanced-force ratio's history
      std::uint64_t       history_bytes = 0; ///< length of history.csv at the checkpoint
      std::vector<std::pair<double, std::string>> vtk_entries;

      /// The checkpoint's scene bytes, with the length of history.csv and the snapshots.
      void
      write(dem::ByteWriter &w, CsvWriter &history, const BallVtkSeries &vtk) const
      {
        w.put(weight);
        w.put(steps);
        w.put(ratios);
        w.put(history.bytes());
        w.put(static_cast<std::uint64_t>(vtk.entries().size()));
        for (const auto &entry : vtk.entries())
          {
            w.put(entry.first);
            w.put(entry.second);
          }
      }

      void
      read(dem::ByteReader r)
      {
        r.get(weight);
        r.get(steps);
        r.get(ratios);
        r.get(history_bytes);
        vtk_entries.resize(r.get<std::uint64_t>());
        for (auto &e : vtk_entries)
          {
            r.get(e.first);
            r.get(e.second);
          }
      }
    };

    class DepositionScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        DemDefaults d;
        d.normal_stiffness = 1e7;
        d.shear_stiffness  = 5e6;
        d.friction         = 0.5;
        d.local_damping    = 0.7;
        d.gravity          = "0, -9.81";
        declare_dem_parameters(prm, d);
        deposition_block().declare(prm);
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        deposition_block().parse(prm);
        require_positive("Deposition/minimum radius", rmin_);
        require_positive("Deposition/maximum radius", rmax_);
        if (rmax_ < rmin_)
          throw InputError("Deposition/maximum radius: must not be below the minimum radius");
        require_positive("Deposition/density", rho_);
        require_non_negative("Deposition/grid gap", gap_);
        require_positive("Deposition/ratio tolerance", tol_);
        require_non_negative("Deposition/top stress", top_);
        require_positive("Deposition/servo speed", servo_speed_);
      }

      /// Resumable: checkpoints between history rows; the scene state is DepositionState.
      bool
      resumable() const override
      {
        return true;
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        Checkpointer *const checkpoint = ctx.checkpoint;
        const bool          resuming   = checkpoint && checkpoint->resuming();
        const dem::Domain   domain     = box();
        dem::Simulation     sim(ctx.comm, domain, dem_.sim, dem_.ball_law, dem_.wall_law);
        add_walls(sim, domain);
        DepositionState state;
        if (resuming)
          {
            state.read(checkpoint->scene_state());
            checkpoint->restore(sim);
            ctx.pcout << "deposition: resuming at step " << sim.step() << std::endl;
          }
        else
          {
            state.weight = add_balls(sim);
            sim.setup();
          }
        ctx.pcout << "deposition: " << sim.total_balls() << " balls, dt = " << sim.time_step()
                  << " s" << std::endl;
        const double ratio = settle(ctx, sim, state);
        report(ctx, sim, state, ratio, summary);
      }

    private:
      /// The Deposition entries.
      ParameterBlock
      deposition_block()
      {
        using dealii::Patterns::Double;
        using dealii::Patterns::Integer;
        ParameterBlock b("Deposition");
        b.add("columns",
              cols_,
              "100",
              Integer(2),
              "Balls per row of the initial staggered grid (sets the box width).");
        b.add("rows", rows_, "100", Integer(0), "Rows of the grid.");
        b.add("minimum radius", rmin_, "0.008", Double(), "m");
        b.add("maximum radius", rmax_, "0.012", Double(), "m");
        b.add("density", rho_, "2650", Double(), "kg/m^3");
        b.add("grid gap",
              gap_,
              "0.1",
              Double(),
              "Gap between grid cells of size 2 R_max, as a fraction of R_max.");
        b.add("ratio tolerance",
              tol_,
              "1e-5",
              Double(),
              "Stop when the unbalanced-force ratio is below this.");
        b.add("maximum steps",
              max_,
              "400000",
              Integer(1),
              "Give up (exit code 1) after this many steps.");
        b.add("seed", seed_, "7", Integer(0), "Random seed.");
        b.add("top stress",
              top_,
              "0",
              Double(),
              "If positive: a servo wall on top presses the deposit with this "
              "stress (Pa, force per unit width); 0 = no top wall.");
        b.add(
          "servo speed", servo_speed_, "0.5", Double(), "Largest speed of the servo wall (m/s).");
        return b;
      }

      /// Staggered (hexagonal) rows of cells of size 2 R_max (1 + gap): the balls start near
      /// their final density, so the deposition is settling rather than a long collapse.
      double
      cell() const
      {
        return 2 * rmax_ * (1 + gap_);
      }
      double
      row() const
      {
        return cell() * std::sqrt(3.0) / 2;
      }

      /// The box, periodic in x, tall enough for the grid.
      dem::Domain
      box() const
      {
        dem::Domain domain;
        domain.lo       = dem::Vec2(0, 0);
        domain.hi       = dem::Vec2(cols_ * cell(), (rows_ + 2) * row() + cell());
        domain.periodic = {{true, false}};
        return domain;
      }

      /// Phase 1: the floor and, with a top stress, the servo wall on top.
      void
      add_walls(dem::Simulation &sim, const dem::Domain &domain) const
      {
        dem::Wall floor;
        floor.p0 = dem::Vec2(-domain.hi.x(), 0); // longer than the box: no seam at the ends
        floor.p1 = dem::Vec2(2 * domain.hi.x(), 0);
        sim.add_wall(floor);
        const double width = domain.hi.x();
        if (top_ > 0)
          {
            // Drawn right to left: its inward normal points down (walls.h). REFERENCE.md 3.2.
            dem::Wall top;
            top.p0           = dem::Vec2(2 * width, domain.hi.y());
            top.p1           = dem::Vec2(-width, domain.hi.y());
            top.servo        = true;
            top.target_force = top_ * width;
            top.max_speed    = servo_speed_;
            sim.add_wall(top);
          }
      }

      /// Phase 2: the balls on their grid; returns their weight.
      double
      add_balls(dem::Simulation &sim) const
      {
        const double cell = this->cell(), row = this->row();
        double       weight = 0;
        Random       rng(seed_);
        const double g = dem_.sim.gravity.norm();
        for (long r = 0; r < rows_; ++r)
          for (long c = 0; c < cols_; ++c)
            {
              const double    R = rng.uniform(rmin_, rmax_);
              const dem::Vec2 p((c + 0.25 + 0.5 * (r % 2)) * cell, 0.5 * cell + r * row);
              auto            b = dem::Simulation::make_ball(r * cols_ + c, p, R, rho_);
              weight += b.mass * g;
              sim.add_ball(b);
            }
        return weight;
      }

      /// Phase 3: cycles until the unbalanced-force ratio is below the tolerance (and the top
      /// wall at its stress) or Deposition/maximum steps; a row of history.csv and a
      /// possible checkpoint every `Output/history interval` steps. Returns the last ratio.
      double
      settle(const RunContext &ctx, dem::Simulation &sim, DepositionState &state) const
      {
        const bool   resuming = ctx.checkpoint && ctx.checkpoint->resuming();
        const double width    = box().hi.x();
        CsvWriter    history =
          resuming ? CsvWriter(ctx.output_dir / "history.csv", ctx.comm, state.history_bytes) :
                        CsvWriter(ctx.output_dir / "history.csv",
                               {"step", "t", "unbalanced_ratio", "floor_force_N", "kinetic_J"},
                               ctx.comm);
        Progress      progress(ctx.comm, dem_.progress_interval_s);
        BallVtkSeries vtk(ctx.output_dir, ctx.comm);
        if (resuming)
          vtk.restore_entries(state.vtk_entries);
        else
          vtk.write(sim);
        const std::uint64_t chunk = dem_.history_interval;
        double              ratio = 1;
        // Do not stop in the first steps: the balls are still at rest in the air there.
        while (sim.step() < max_)
          {
            sim.cycle(chunk);
            const auto &d = sim.diagnostics();
            ratio         = d.unbalanced_ratio;
            history.row(
              {double(d.step), d.time, ratio, sim.walls()[0].normal_force(), d.kinetic_energy});
            state.steps.push_back(d.step);
            state.ratios.push_back(ratio);
            progress.update(sim, -1);
            if (dem_.vtk_interval > 0 && sim.step() % dem_.vtk_interval < chunk)
              vtk.write(sim);
            const bool servo_ok =
              top_ == 0 || std::abs(sim.walls()[1].normal_force() / (top_ * width) - 1) < 1e-4;
            if (ratio < tol_ && servo_ok && d.contacts > 0 && sim.step() > 10 * chunk)
              break;
            if (ctx.checkpoint)
              ctx.checkpoint->safe_point(sim,
                                         [&](dem::ByteWriter &w) { state.write(w, history, vtk); });
          }
        vtk.write(sim);
        return ratio;
      }

      /// Phase 4: the floor reaction against the weight (and the top wall's force), in the
      /// summary; balls.csv and the ratio plot. A deposition that did not settle fails.
      void
      report(const RunContext      &ctx,
             dem::Simulation       &sim,
             const DepositionState &state,
             double                 ratio,
             Summary               &summary) const
      {
        const double width       = box().hi.x();
        const double weight      = state.weight;
        const double floor_force = sim.walls()[0].normal_force();
        const double top_force   = top_ > 0 ? sim.walls()[1].normal_force() : 0.0;
        const double err         = std::abs(floor_force / (weight + top_ * width) - 1);
        ctx.pcout << "deposition: ratio " << ratio << " after " << sim.step() << " steps; floor "
                  << floor_force << " N, weight " << weight << " N, relative difference " << err
                  << std::endl;
        summary.set("balls", sim.total_balls());
        summary.set("steps", static_cast<long>(sim.step()));
        summary.set("unbalanced_ratio", ratio);
        summary.set("floor_reaction_N", floor_force);
        summary.set("total_weight_N", weight);
        summary.set("floor_reaction_relative_error", err);
        summary.set("top_wall_force_N", top_force);
        summary.set("top_wall_target_N", top_ * width);
        summary.set("converged", ratio < tol_);
        const auto all = sim.gather_balls();
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          write_balls_csv(ctx.output_dir / "balls.csv", all);
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          write_svg_plot(ctx.output_dir / "ratio.svg",
                         {"Deposition: unbalanced-force ratio", "step", "ratio", false, true},
                         {{"cairn", state.steps, state.ratios}});
        if (ratio >= tol_)
          throw std::runtime_error("deposition: ratio " + std::to_string(ratio) +
                                   " still above the tolerance after Deposition/maximum steps");
      }

      DemConfig     dem_;
      long          cols_ = 0, rows_ = 0;
      double        rmin_ = 0, rmax_ = 0, rho_ = 0, gap_ = 0, tol_ = 0;
      std::uint64_t max_ = 0, seed_ = 0;
      double        top_ = 0, servo_speed_ = 0;
    };
  } // namespace

  namespace
  {
    const SceneRegistration
      registration("deposition",
                   "gravity deposition into a periodic box: floor reaction = weight",
                   make_scene<DepositionScene>);
  } // namespace
} // namespace cairn
