// Creep of an unbonded, frictional hexagonal assembly under constant stress, advanced in
// physical time by creep steps (dem/creep.h, docs/creep.md).
//
// Equal discs on a hexagonal lattice of vertical columns (touching: the stress-free reference)
// in a box periodic in x rest on a fixed floor; a constant force p sqrt(3) R down on the top
// ball of every column loads it (vertical stress p, no lateral strain: the period is fixed,
// a zero displacement that the creep scales like any other). The vertical contacts and the
// +-30 degree ones are all compressed, and the inclined ones carry shear forces too. (Rows
// along x instead leave the horizontal contacts at zero force under this load, and side walls
// or side forces leave boundary contacts with almost no normal force: not linear.)
//
// What it shows:
//  - When every chain (normal and shear, ball-ball and ball-wall) has the same shape (the same
//    K_k/K_m, retardation time C_k/K_k and, for Burgers, Maxwell time C_m/K_m), the contact
//    forces stay those of the elastic state and every displacement is its instantaneous value
//    times J(t)/J(0) (REFERENCE.md 2.2, correspondence principle), so the strain of the
//    specimen in either direction is
//      eps(t)/eps(0) = 1 + (K_m/K_k)(1 - exp(-K_k t/C_k)) + K_m t/C_m
//    (no C_m term for generalized Kelvin): the creep stepping reproduces it for any Delta t.
//  - Otherwise (e.g. a shear chain with another retardation time) the forces redistribute and
//    the creep stepping has a splitting error: `Creep/error table steps` runs the assembly again
//    with fixed steps and prints the error against the closed form and against a reference run
//    with small steps, with the cost (creep steps, explicit steps, wall time), to
//    creep_error.csv and summary.json.
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "cases/driver/creep_parameters.h"
#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "dem/creep.h"
#include "dem/error.h"

namespace cairn
{
  namespace
  {
    using dem::Vec2;

    /// The shape of a chain: K_k/K_m, C_k/K_k (retardation time), K_m/C_m (1/Maxwell time).
    struct Shape
    {
      double stiffness_ratio, retardation, inv_maxwell;
    };
    Shape
    shape_of(const dem::ViscoelasticUnit &u)
    {
      return {u.kk / u.km, u.ck / u.kk, u.km * u.inv_cm};
    }
    bool
    same_shape(const Shape &a, const Shape &b)
    {
      auto close = [](double x, double y) {
        return std::abs(x - y) <= 1e-12 * std::max(std::abs(x), std::abs(y));
      };
      return close(a.stiffness_ratio, b.stiffness_ratio) && close(a.retardation, b.retardation) &&
             close(a.inv_maxwell, b.inv_maxwell);
    }

    /// The normal and shear chains of a Kelvin or Burgers law.
    const dem::viscoelastic_detail::ViscoelasticLawBase &
    chains(const dem::ContactModel &m)
    {
      if (const auto *k = std::get_if<dem::KelvinLaw>(&m))
        return *k;
      return std::get<dem::BurgersLaw>(m);
    }

    /// One creep run: its strains at the sample times and at every creep step, and its cost.
    struct CreepRun
    {
      double              t0 = 0, eyy0 = 0, emid0 = 0; ///< the instantaneous state
      std::vector<double> t, ratio_yy, ratio_mid;      ///< at every creep step
      std::vector<double> sample_t, sample_yy, sample_mid;
      double              max_error_yy = 0, max_error_mid = 0; ///< against the closed form
      double              min_step = HUGE_VAL, max_step = 0;   ///< creep steps but the last
      double              last_step   = 0;
      std::uint64_t       creep_steps = 0, explicit_steps = 0, shrunk = 0;
      bool                converged = true;
      long                contacts0 = 0, contacts1 = 0;
      double              shear_over_normal = 0; ///< mean |f_s| / mean f_n, ball-ball contacts
      double              wall_s            = 0; ///< creep phase
    };

    class CreepAssemblyScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        DemDefaults d;
        d.model     = "kelvin";
        d.kelvin_km = 1e8;
        d.kelvin_kk = 4e8;
        d.kelvin_ck = 4e8 * 86400; // retardation time C_k/K_k = 1 day
        d.friction  = 10;          // no slip
        declare_dem_parameters(prm, d);
        assembly_block().declare(prm);
        creep_block(creep_).declare(prm);
        table_block().declare(prm);
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        if (std::holds_alternative<dem::LinearLaw>(dem_.ball_law))
          throw InputError("Contact/model: this scene is about creep: kelvin or burgers, got "
                           "linear");
        assembly_block().parse(prm);
        if (cols_ % 2)
          throw InputError("Assembly/columns: must be even (periodic in x), got " +
                           std::to_string(cols_));
        require_positive("Assembly/radius", R_);
        require_positive("Assembly/density", rho_);
        require_positive("Assembly/vertical stress", p_);
        creep_block(creep_).parse(prm);
        table_block().parse(prm);
        for (const double s : table_)
          require_positive("Creep/error table steps", s);
        require_positive("Creep/error table reference step", reference_step_);
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        const auto &law = chains(dem_.ball_law), &wlaw = chains(dem_.wall_law);
        const Shape shape = shape_of(law.normal);
        homogeneous_      = same_shape(shape, shape_of(law.shear)) &&
                       same_shape(shape, shape_of(wlaw.normal)) &&
                       same_shape(shape, shape_of(wlaw.shear));
        const double tr = shape.retardation;

        CsvWriter      history(ctx.output_dir / "history.csv",
                          {"t_s",
                                "step_s",
                                "ratio_strain",
                                "ratio_middle",
                                "closed_form",
                                "force_change",
                                "unbalanced_ratio",
                                "explicit_steps",
                                "cracks"},
                          ctx.comm);
        const CreepRun main  = simulate(ctx, creep_.stepper, {}, &history, true);
        const double   g_end = main.t.empty() ? 1.0 : closed_form(main.t.back(), main.t0);
        ctx.pcout << "creep_assembly: " << (homogeneous_ ? "same" : "different")
                  << " chain shapes; instantaneous strain eps " << main.eyy0
                  << ", middle displacement " << main.emid0
                  << "; at t = " << (main.t.empty() ? 0.0 : main.t.back()) << " s eps/eps_0 "
                  << (main.ratio_yy.empty() ? 1.0 : main.ratio_yy.back()) << " (closed form "
                  << g_end << "); largest error " << main.max_error_yy << " (strain), "
                  << main.max_error_mid << " (middle); " << main.creep_steps << " creep steps, "
                  << main.explicit_steps << " explicit steps" << std::endl;

        summary.set("model", dem::model_name(dem_.ball_law));
        summary.set("homogeneous", homogeneous_);
        summary.set("retardation_time_s", tr);
        summary.set("relaxation_time_s", law.normal.tau());
        summary.set("maxwell_time_s", law.normal.is_kelvin() ? -1.0 : 1.0 / shape.inv_maxwell);
        summary.set("strain_instantaneous_yy", main.eyy0);
        summary.set("displacement_instantaneous_middle_m", main.emid0);
        summary.set("time_final_s", main.t.empty() ? main.t0 : main.t.back());
        summary.set("creep_ratio_final", main.ratio_yy.empty() ? 1.0 : main.ratio_yy.back());
        summary.set("creep_ratio_final_middle",
                    main.ratio_mid.empty() ? 1.0 : main.ratio_mid.back());
        summary.set("creep_ratio_closed_form_final", g_end);
        summary.set("max_relative_error_strain", main.max_error_yy);
        summary.set("max_relative_error_middle", main.max_error_mid);
        summary.set("max_relative_error", std::max(main.max_error_yy, main.max_error_mid));
        summary.set("creep_steps", static_cast<long>(main.creep_steps));
        summary.set("creep_steps_shrunk", static_cast<long>(main.shrunk));
        summary.set("explicit_steps", static_cast<long>(main.explicit_steps));
        summary.set("min_creep_step_over_retardation", main.min_step / tr);
        summary.set("max_creep_step_over_retardation", main.max_step / tr);
        summary.set("last_creep_step_over_retardation", main.last_step / tr);
        summary.set("equilibria_converged", main.converged);
        summary.set("contacts_initial", main.contacts0);
        summary.set("contacts_final", main.contacts1);
        summary.set("shear_over_normal_force", main.shear_over_normal);
        summary.set("creep_wall_time_s", main.wall_s);

        if (!table_.empty())
          error_table(ctx, main, summary);
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0 && !main.t.empty())
          {
            std::vector<double> closed;
            for (const double t : main.t)
              closed.push_back(closed_form(t, main.t0));
            write_svg_plot(ctx.output_dir / "creep.svg",
                           {"Creep of the assembly: strain / instantaneous strain",
                            "t (s)",
                            "eps/eps_0",
                            true,
                            false},
                           {{"eps", main.t, main.ratio_yy, true},
                            {"middle of the columns", main.t, main.ratio_mid, true},
                            {"closed form J(t)/J(0)", main.t, closed, false, true}});
          }
      }

    private:
      ParameterBlock
      assembly_block()
      {
        using dealii::Patterns::Double;
        using dealii::Patterns::Integer;
        ParameterBlock b("Assembly");
        b.add("columns",
              cols_,
              "10",
              Integer(2),
              "Columns of the lattice (even: the box is periodic in x).");
        b.add("rows", rows_, "10", Integer(2), "Balls per column.");
        b.add("radius", R_, "0.01", Double(), "m");
        b.add("density", rho_, "2650", Double(), "kg/m^3");
        b.add("vertical stress",
              p_,
              "1500",
              Double(),
              "p (Pa, unit thickness): force p 2R down on every top-row ball.");
        b.add("ramp steps",
              ramp_,
              "5000",
              Integer(100),
              "Explicit steps over which the loads grow to their value.");
        return b;
      }

      /// The scene's own Creep entries: the error table's runs.
      ParameterBlock
      table_block()
      {
        ParameterBlock b("Creep");
        b.add("samples",
              samples_,
              "10",
              dealii::Patterns::Integer(1),
              "Times k duration/samples at which the runs of the error table are "
              "compared (their creep steps are cut to land on them).");
        b.add_text("error table steps",
                   "",
                   dealii::Patterns::List(dealii::Patterns::Double(), 0),
                   "Fixed creep steps, in retardation times C_k/K_k of the normal "
                   "chain, of the error table; empty: no table.",
                   [this](const std::string &text) {
                     table_.clear();
                     for (const auto &s : dealii::Utilities::split_string_list(text))
                       table_.push_back(dealii::Utilities::string_to_double(s));
                   });
        b.add("error table reference step",
              reference_step_,
              "0.01",
              dealii::Patterns::Double(),
              "Fixed creep step of the table's reference run (retardation times).");
        return b;
      }

      /// J(t)/J(t0) of the normal ball chain (REFERENCE.md 2.2), K_m J(t) = 1 + (K_m/K_k)(1 -
      /// exp(-K_k t/C_k)) + K_m t/C_m.
      double
      closed_form(double t, double t0) const
      {
        const auto &u   = chains(dem_.ball_law).normal;
        auto        kmj = [&](double s) {
          return 1 + u.km / u.kk * -std::expm1(-u.kk * s / u.ck) + u.km * s * u.inv_cm;
        };
        return kmj(t) / kmj(t0);
      }

      /**
       * Initial position of ball `id`: the lattice at spacing 2R (1 - 1e-12), so that every
       * neighbour pair and every ball on a wall touches from the first step (at exactly 2R,
       * rounding decides). A contact that forms later starts its shear spring where it
       * touches, not in the reference: an eigenstrain that the creep of the others does not
       * scale (measured: 0.5 % off j(t)/j(0)). The prestress K_m 2R 1e-12 ~ 2e-6 N is 1e-7 of
       * the contact forces.
       */
      Vec2
      initial_position(long id) const
      {
        const long   c = id / rows_, r = id % rows_;
        const double a = R_ * (1 - 1e-12);
        return Vec2(a * std::sqrt(3.0) * (c + 0.5), a * (1 + 2 * r + (c % 2)));
      }

      /// The constant force on ball `id`: p sqrt(3) R down on the top ball of every column.
      Vec2
      load(long id) const
      {
        return id % rows_ == rows_ - 1 ? Vec2(0, -p_ * std::sqrt(3.0) * R_) : Vec2::Zero();
      }

      /// Two displacement measures, compression negative, on rank 0 and broadcast: the strain
      /// of the specimen (mean vertical displacement of the top balls over the height) and
      /// the mean vertical displacement of the balls in the middle of every column (m).
      void
      strains(const dem::Simulation &sim, double &eyy, double &emid) const
      {
        const auto all  = sim.gather_balls();
        double     e[2] = {0, 0};
        if (!all.empty())
          {
            const double H = initial_position(rows_ - 1).y() + R_;
            for (const auto &b : all)
              {
                const Vec2 x0 = initial_position(b.id);
                if (b.id % rows_ == rows_ - 1)
                  e[0] += (b.x.y() - x0.y()) / H / cols_;
                if (b.id % rows_ == rows_ / 2)
                  e[1] += (b.x.y() - x0.y()) / cols_;
              }
          }
        MPI_Bcast(e, 2, MPI_DOUBLE, 0, sim.comm());
        eyy  = e[0];
        emid = e[1];
      }

      /// Touching contacts and mean |f_s| / mean f_n of the ball-ball contacts (rank 0, bcast).
      static void
      contact_measures(const dem::Simulation &sim, long &contacts, double &ratio)
      {
        const auto f    = sim.gather_pair_forces();
        double     v[3] = {static_cast<double>(f.size()), 0, 0};
        for (const auto &c : f)
          if (c.key.a >= 0 && !c.bond)
            {
              v[1] += c.fn;
              v[2] += std::abs(c.fs);
            }
        MPI_Bcast(v, 3, MPI_DOUBLE, 0, sim.comm());
        contacts = static_cast<long>(v[0]);
        ratio    = v[1] > 0 ? v[2] / v[1] : 0;
      }

      /**
       * Builds the assembly, brings it to its instantaneous equilibrium and creeps it to the
       * duration with `cp`. `sample_times` cut the creep steps (the error table's runs);
       * `history` gets one row per creep step; `verbose` prints progress lines.
       */
      CreepRun
      simulate(const RunContext           &ctx,
               const dem::CreepParameters &cp,
               const std::vector<double>  &sample_times,
               CsvWriter                  *history,
               bool                        verbose) const
      {
        dem::Domain domain;
        domain.lo       = Vec2(0, -2 * R_);
        domain.hi       = Vec2(cols_ * std::sqrt(3.0) * R_ * (1 - 1e-12), 2 * R_ * (rows_ + 2));
        domain.periodic = {{true, false}};
        const double    width = domain.hi.x();
        dem::Simulation sim(ctx.comm, domain, dem_.sim, dem_.ball_law, dem_.wall_law);
        dem::Wall       floor;
        floor.p0 = Vec2(-width, 0); // inward normal +y; longer than the box: no seam
        floor.p1 = Vec2(2 * width, 0);
        sim.add_wall(floor);
        for (long id = 0; id < rows_ * cols_; ++id)
          {
            sim.add_ball(dem::Simulation::make_ball(id, initial_position(id), R_, rho_));
          }
        sim.setup();
        // The loads grow linearly over the ramp (100 increments), then are held: a sudden load
        // would make the weakly loaded contacts open and close again in the transient (each
        // re-formed contact an eigenstrain, see initial_position).
        for (int k = 1; k <= 100; ++k)
          {
            for (long id = 0; id < rows_ * cols_; ++id)
              sim.set_external_force(id, 0.01 * k * load(id));
            sim.cycle(std::max<std::uint64_t>(1, ramp_ / 100));
          }

        CreepRun          run;
        dem::CreepStepper stepper(cp);
        bool              ok = true;
        stepper.equilibrate(sim, ok);
        run.converged = ok;
        run.t0        = sim.time();
        strains(sim, run.eyy0, run.emid0);
        contact_measures(sim, run.contacts0, run.shear_over_normal);

        const auto  start       = std::chrono::steady_clock::now();
        auto        last        = start;
        std::size_t next_sample = 0;
        while (sim.time() < creep_.duration)
          {
            while (next_sample < sample_times.size() && sample_times[next_sample] <= sim.time())
              ++next_sample; // passed (the explicit steps overshoot a sample time slightly)
            const double target =
              next_sample < sample_times.size() ? sample_times[next_sample] : creep_.duration;
            const dem::CreepStepReport r = stepper.step(sim, target - sim.time());
            run.converged                = run.converged && r.converged;
            double eyy, emid;
            strains(sim, eyy, emid);
            const double g = closed_form(r.time, run.t0);
            run.t.push_back(r.time);
            run.ratio_yy.push_back(eyy / run.eyy0);
            run.ratio_mid.push_back(emid / run.emid0);
            run.max_error_yy  = std::max(run.max_error_yy, std::abs(eyy / run.eyy0 / g - 1));
            run.max_error_mid = std::max(run.max_error_mid, std::abs(emid / run.emid0 / g - 1));
            if (sim.time() < creep_.duration)
              {
                run.min_step = std::min(run.min_step, r.step);
                run.max_step = std::max(run.max_step, r.step);
              }
            run.last_step = r.step;
            if (next_sample < sample_times.size() && sim.time() >= sample_times[next_sample])
              {
                run.sample_t.push_back(sim.time());
                run.sample_yy.push_back(eyy / run.eyy0);
                run.sample_mid.push_back(emid / run.emid0);
              }
            if (history)
              history->row({r.time,
                            r.step,
                            eyy / run.eyy0,
                            emid / run.emid0,
                            g,
                            r.force_change,
                            r.ratio,
                            static_cast<double>(r.explicit_steps),
                            static_cast<double>(r.cracks_total)});
            const auto now = std::chrono::steady_clock::now();
            if (verbose &&
                (std::chrono::duration<double>(now - last).count() >= dem_.progress_interval_s ||
                 !(sim.time() < creep_.duration)))
              {
                ctx.pcout << "  " << dem::progress_line(r) << std::endl;
                last = now;
              }
          }
        run.wall_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        run.creep_steps    = stepper.state().creep_steps;
        run.explicit_steps = stepper.state().explicit_steps;
        run.shrunk         = stepper.state().shrunk;
        double ignored;
        contact_measures(sim, run.contacts1, ignored);
        if (run.min_step == HUGE_VAL)
          run.min_step = run.last_step;
        return run;
      }

      /// Fixed creep steps (the table's) against the closed form and a small-step reference.
      void
      error_table(const RunContext &ctx, const CreepRun &, Summary &summary) const
      {
        const double        tr = shape_of(chains(dem_.ball_law).normal).retardation;
        std::vector<double> samples;
        for (long k = 1; k <= samples_; ++k)
          samples.push_back(creep_.duration * k / samples_);
        auto fixed = [&](double step_over_tr) {
          dem::CreepParameters cp = creep_.stepper;
          cp.initial_step = cp.minimum_step = cp.maximum_step = step_over_tr * tr;
          cp.growth                                           = 1;
          return simulate(ctx, cp, samples, nullptr, false);
        };
        ctx.pcout << "creep_assembly: error table, reference run with steps of " << reference_step_
                  << " t_r" << std::endl;
        const CreepRun      ref = fixed(reference_step_);
        CsvWriter           csv(ctx.output_dir / "creep_error.csv",
                      {"step_over_retardation",
                                 "creep_steps",
                                 "explicit_steps",
                                 "wall_s",
                                 "error_closed_form",
                                 "error_reference"},
                      ctx.comm);
        std::vector<double> steps, creep_steps, explicit_steps, wall, err_cf, err_ref;
        auto                errors = [&](const CreepRun &r, double &cf, double &rf) {
          cf = rf             = 0;
          const std::size_t n = std::min(r.sample_t.size(), ref.sample_t.size());
          for (std::size_t k = 0; k < n; ++k)
            {
              const double g = closed_form(r.sample_t[k], r.t0);
              cf =
                std::max({cf, std::abs(r.sample_yy[k] / g - 1), std::abs(r.sample_mid[k] / g - 1)});
              rf = std::max({rf,
                             std::abs(r.sample_yy[k] / ref.sample_yy[k] - 1),
                             std::abs(r.sample_mid[k] / ref.sample_mid[k] - 1)});
            }
          if (n < static_cast<std::size_t>(samples_))
            rf = HUGE_VAL; // a run that missed a sample time cannot be compared
        };
        double ref_cf, ref_rf;
        errors(ref, ref_cf, ref_rf);
        ctx.pcout << "  step/t_r  creep steps  explicit steps  wall s    error (closed form)  "
                     "error (reference)"
                  << std::endl;
        for (const double s : table_)
          {
            const CreepRun r = fixed(s);
            double         cf, rf;
            errors(r, cf, rf);
            steps.push_back(s);
            creep_steps.push_back(r.creep_steps);
            explicit_steps.push_back(r.explicit_steps);
            wall.push_back(r.wall_s);
            err_cf.push_back(cf);
            err_ref.push_back(rf);
            csv.row({s, double(r.creep_steps), double(r.explicit_steps), r.wall_s, cf, rf});
            char line[160];
            std::snprintf(line,
                          sizeof line,
                          "  %8.3g  %11llu  %14llu  %7.3g  %19.3e  %17.3e",
                          s,
                          static_cast<unsigned long long>(r.creep_steps),
                          static_cast<unsigned long long>(r.explicit_steps),
                          r.wall_s,
                          cf,
                          rf);
            ctx.pcout << line << std::endl;
          }
        summary.set("table_reference_step_over_retardation", reference_step_);
        summary.set("table_reference_error_closed_form", ref_cf);
        summary.set("table_reference_creep_steps", static_cast<long>(ref.creep_steps));
        summary.set("table_step_over_retardation", steps);
        summary.set("table_creep_steps", creep_steps);
        summary.set("table_explicit_steps", explicit_steps);
        summary.set("table_wall_s", wall);
        summary.set("table_error_closed_form", err_cf);
        summary.set("table_error_reference", err_ref);
      }

      DemConfig           dem_;
      CreepSettings       creep_;
      long                cols_ = 0, rows_ = 0, samples_ = 0;
      std::uint64_t       ramp_ = 0;
      double              R_ = 0, rho_ = 0, p_ = 0;
      std::vector<double> table_;
      double              reference_step_ = 0;
      bool                homogeneous_    = false;
    };
  } // namespace

  namespace
  {
    const SceneRegistration registration(
      "creep_assembly",
      "hexagonal assembly under constant stress, creep steps in physical time against J(t)/J(0)",
      make_scene<CreepAssemblyScene>);
  } // namespace
} // namespace cairn
