// A small gravity pile with generalized Kelvin contacts: balls with radii
// uniform in [R_min, R_max] fall from a loose staggered grid onto a floor wall in a box that is
// periodic in x, with no local damping, and creep toward their relaxed state.
//
// What it shows:
//  - The critical time step uses the instantaneous stiffness K_m (REFERENCE.md 2.4): at setup
//    the scene recounts every ball's potential contacts (pairs within the skin, the floor) by
//    brute force and rebuilds PFC's estimate min sqrt(m / sum (k_n + k_s)), sqrt(I / sum k_s R^2)
//    with k = K_m; the engine's value must match it to round-off.
//  - Creep: under (nearly) constant gravity loads every contact creeps at constant force,
//    u(t) = F [1/K_m + (1/K_k)(1 - exp(-K_k t / C_k))] (REFERENCE.md 2.2). If the shear chain
//    has the same K_m/K_k ratio and the same retardation time C_k/K_k as the normal one, all
//    compliances of the network scale by the same factor J(t)/J(0) (the correspondence
//    principle): the contact forces stay those of the elastic pile and every overlap grows by
//    1 + (K_m/K_k)(1 - exp(-K_k t/C_k)), up to (K_m+K_k)/K_k when fully relaxed (geometric
//    nonlinearity is of the order of overlap/R ~ 1e-3 here).
//  - Energy: kinetic + stored spring energy (series springs and Kelvin springs, both
//    directions) + gravitational potential never grows: the Kelvin dashpots, the optional
//    viscous contact dashpots and Coulomb slip only dissipate.
#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "common.h"
#include "dem/error.h"

namespace cairn
{
  namespace
  {
    class KelvinPileScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        DemDefaults d;
        d.model         = "kelvin";
        d.kelvin_km     = 2e6;
        d.kelvin_kk     = 2e6;
        d.kelvin_ck     = 2e6; // retardation time C_k/K_k = 1 s
        d.friction      = 0.5;
        d.local_damping = 0.0;
        d.gravity       = "0, -9.81";
        declare_dem_parameters(prm, d);
        prm.enter_subsection("Pile");
        prm.declare_entry("columns",
                          "20",
                          dealii::Patterns::Integer(2),
                          "Balls per row of the initial staggered grid (sets the box width).");
        prm.declare_entry("rows", "20", dealii::Patterns::Integer(1), "Rows of the grid.");
        prm.declare_entry("minimum radius", "0.008", dealii::Patterns::Double(), "m");
        prm.declare_entry("maximum radius", "0.012", dealii::Patterns::Double(), "m");
        prm.declare_entry("density", "2650", dealii::Patterns::Double(), "kg/m^3");
        prm.declare_entry("grid gap",
                          "0.3",
                          dealii::Patterns::Double(),
                          "Gap between grid cells of size 2 R_max, as a fraction of R_max.");
        prm.declare_entry("duration", "5", dealii::Patterns::Double(), "Simulated time (s).");
        prm.declare_entry("settled ratio",
                          "1e-3",
                          dealii::Patterns::Double(),
                          "The pile counts as settled (elastic, instantaneous state) at the "
                          "first record whose unbalanced-force ratio is below this.");
        prm.declare_entry("seed", "7", dealii::Patterns::Integer(0), "Random seed.");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        prm.enter_subsection("Pile");
        cols_     = prm.get_integer("columns");
        rows_     = prm.get_integer("rows");
        rmin_     = prm.get_double("minimum radius");
        rmax_     = prm.get_double("maximum radius");
        rho_      = prm.get_double("density");
        gap_      = prm.get_double("grid gap");
        duration_ = prm.get_double("duration");
        settled_  = prm.get_double("settled ratio");
        seed_     = prm.get_integer("seed");
        prm.leave_subsection();
        if (!std::holds_alternative<dem::KelvinLaw>(dem_.ball_law))
          throw InputError("Contact/model: this scene is about the kelvin law, got " +
                           dem::model_name(dem_.ball_law));
        require_positive("Pile/minimum radius", rmin_);
        require_positive("Pile/maximum radius", rmax_);
        if (rmax_ < rmin_)
          throw InputError("Pile/maximum radius: must not be below the minimum radius");
        require_positive("Pile/density", rho_);
        require_non_negative("Pile/grid gap", gap_);
        require_positive("Pile/duration", duration_);
        require_positive("Pile/settled ratio", settled_);
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        double          width = 0;
        dem::Simulation sim(ctx.comm, domain(width), dem_.sim, dem_.ball_law, dem_.wall_law);
        add_floor_and_balls(sim, width);
        sim.setup();
        const double       dt_over_tau_trapezoidal = warn_stiff_viscoelastic(sim, dem_, std::cerr);
        const auto         balls                   = sim.gather_balls();
        const CriticalStep step                    = critical_step(ctx, sim, balls, width);
        const CreepRecords creep                   = creep_run(ctx, sim, balls, width);
        report(ctx, sim, step, creep, dt_over_tau_trapezoidal, summary);
        BallVtkSeries vtk(ctx.output_dir, ctx.comm);
        vtk.write(sim);
      }

    private:
      /// PFC's critical step min sqrt(m / sum k), sqrt(I / sum k_s R^2) rebuilt from a
      /// brute-force count of every ball's potential contacts (rank 0), and the engine's.
      struct CriticalStep
      {
        double from_km      = std::numeric_limits<double>::infinity(); ///< k = K_m
        double from_relaxed = std::numeric_limits<double>::infinity(); ///< relaxed stiffness
        double engine       = 0;
      };

      /// What the creep run records: the series of the plots and the settled and last values.
      struct CreepRecords
      {
        std::vector<double> ts, energy, ratio_series;
        double              e_max_increase = 0, e_max_increase_settled = 0;
        double              t_settled = -1, overlap_settled = 0, overlap_last = 0;
        double              e_scale            = 0;
        double              min_ratio_increase = HUGE_VAL; // smallest rise between records
        double              floor_settled = 0, floor_last = 0;
      };

      /// The box, periodic in x, tall enough for the grid; its width in `width`.
      dem::Domain
      domain(double &width) const
      {
        const double cell = 2 * rmax_ * (1 + gap_);
        const double row  = cell * std::sqrt(3.0) / 2;
        dem::Domain  domain;
        domain.lo       = dem::Vec2(0, 0);
        domain.hi       = dem::Vec2(cols_ * cell, (rows_ + 2) * row + cell);
        domain.periodic = {{true, false}};
        width           = domain.hi.x();
        return domain;
      }

      /// Phase 1: the floor and the balls on their loose staggered grid.
      void
      add_floor_and_balls(dem::Simulation &sim, double width) const
      {
        const double cell = 2 * rmax_ * (1 + gap_);
        const double row  = cell * std::sqrt(3.0) / 2;
        dem::Wall    floor;
        floor.p0 = dem::Vec2(-width, 0); // longer than the box: no seam at the ends
        floor.p1 = dem::Vec2(2 * width, 0);
        sim.add_wall(floor);
        Random rng(seed_);
        for (long r = 0; r < rows_; ++r)
          for (long c = 0; c < cols_; ++c)
            {
              const double    R = rng.uniform(rmin_, rmax_);
              const dem::Vec2 p((c + 0.25 + 0.5 * (r % 2)) * cell, 0.5 * cell + r * row);
              sim.add_ball(dem::Simulation::make_ball(r * cols_ + c, p, R, rho_));
            }
      }

      /// Phase 2: the critical step from K_m, PFC's estimate rebuilt from a brute-force pair
      /// count, against the engine's.
      CriticalStep
      critical_step(const RunContext                      &ctx,
                    const dem::Simulation                 &sim,
                    const std::vector<dem::Balls::Record> &balls,
                    double                                 width) const
      {
        const auto  &law  = std::get<dem::KelvinLaw>(dem_.ball_law);
        const auto  &wlaw = std::get<dem::KelvinLaw>(dem_.wall_law);
        CriticalStep out;
        double      &dt_expected = out.from_km, &dt_relaxed = out.from_relaxed;
        const double skin = sim.skin();
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          {
            const double kb = law.normal.km + law.shear.km, ksb = law.shear.km;
            const double kw = wlaw.normal.km + wlaw.shear.km, ksw = wlaw.shear.km;
            // the same with the relaxed stiffnesses, to show the difference
            const double kbr = law.normal.relaxed_stiffness() + law.shear.relaxed_stiffness();
            const double ksr = law.shear.relaxed_stiffness();
            for (std::size_t i = 0; i < balls.size(); ++i)
              {
                const auto &a = balls[i];
                long        n = 0, nw = 0;
                for (std::size_t j = 0; j < balls.size(); ++j)
                  if (j != i && gap(a, balls[j], width) < skin)
                    ++n;
                if (a.x.y() - a.radius < skin) // the floor is the line y = 0
                  ++nw;
                double kt = n * kb + nw * kw, kr = (n * ksb + nw * ksw) * a.radius * a.radius;
                if (n + nw == 0) // at least one contact (simulation.cc)
                  kt = kb, kr = ksb * a.radius * a.radius;
                dt_expected =
                  std::min({dt_expected, std::sqrt(a.mass / kt), std::sqrt(a.inertia / kr)});
                const long m = std::max(1L, n + nw);
                dt_relaxed   = std::min({dt_relaxed,
                                         std::sqrt(a.mass / (m * kbr)),
                                         std::sqrt(a.inertia / (m * ksr * a.radius * a.radius))});
              }
          }
        out.engine = sim.critical_time_step();
        ctx.pcout << "kelvin_pile: " << sim.total_balls() << " balls, dt = " << sim.time_step()
                  << " s; critical step " << out.engine << " s, from K_m " << dt_expected
                  << " s (from the relaxed stiffness it would be " << dt_relaxed << " s)"
                  << std::endl;
        return out;
      }

      /// Phase 3: the pile settles and creeps for `Pile/duration`, a record (history.csv)
      /// every `Output/history interval` steps. `balls`: the balls at the start.
      CreepRecords
      creep_run(const RunContext               &ctx,
                dem::Simulation                &sim,
                std::vector<dem::Balls::Record> balls,
                double                          width) const
      {
        const bool      root = dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0;
        const auto     &wlaw = std::get<dem::KelvinLaw>(dem_.wall_law);
        const dem::Vec2 g    = dem_.sim.gravity;
        CsvWriter       history(ctx.output_dir / "history.csv",
                          {"step",
                                 "t",
                                 "kinetic_J",
                                 "strain_J",
                                 "potential_J",
                                 "total_J",
                                 "mean_overlap_m",
                                 "contacts",
                                 "unbalanced_ratio"},
                          ctx.comm);
        Progress        progress(ctx.comm, dem_.progress_interval_s);
        CreepRecords    out;
        double          prev_e = std::nan("");
        // Floor: in static equilibrium the floor carries the whole weight W (periodic sides),
        // so K_m sum(floor overlaps)/W is 1 in the instantaneous state and (K_m+K_k)/K_k
        // relaxed, however the load is shared among the floor contacts (the chain is linear:
        // sum u_i(t) = int J(t-s) dW_floor(s), J the creep compliance).
        double weight = 0;
        for (const auto &b : balls)
          weight -= b.mass * g.y();
        MPI_Bcast(&weight, 1, MPI_DOUBLE, 0, ctx.comm);
        const double        floor_km = wlaw.normal.km;
        const std::uint64_t chunk    = dem_.history_interval;
        // (the automatic step changes at list builds, as the pile gets denser)
        while (sim.time() < duration_)
          {
            sim.cycle(chunk);
            const auto &d = sim.diagnostics();
            balls         = sim.gather_balls();
            double pot = 0, overlap = 0, floor_sum = 0;
            long   touching = 0;
            if (root)
              {
                // Diagnostics are those of the last step's start, x^n = x^{n+1} - v dt.
                for (const auto &b : balls)
                  pot -= b.mass * g.dot(b.x - b.v * sim.time_step());
                mean_overlap(balls, width, overlap, touching);
                floor_sum = 0;
                for (const auto &b : balls)
                  if (b.x.y() < b.radius)
                    floor_sum += b.radius - b.x.y();
              }
            const double e = d.kinetic_energy + d.strain_energy + pot;
            if (!std::isnan(prev_e))
              {
                out.e_max_increase = std::max(out.e_max_increase, e - prev_e);
                if (out.t_settled >= 0)
                  out.e_max_increase_settled = std::max(out.e_max_increase_settled, e - prev_e);
              }
            out.e_scale = std::max(out.e_scale, d.kinetic_energy + d.strain_energy);
            prev_e      = e;
            if (out.t_settled < 0 && d.unbalanced_ratio < settled_ && touching > 0)
              {
                out.t_settled       = d.time;
                out.overlap_settled = overlap;
                out.floor_settled   = floor_sum * floor_km / weight;
              }
            if (out.t_settled >= 0 && out.overlap_last > 0)
              out.min_ratio_increase = std::min(out.min_ratio_increase,
                                                (overlap - out.overlap_last) / out.overlap_settled);
            out.overlap_last = overlap;
            out.floor_last   = floor_sum * floor_km / weight;
            history.row({double(d.step),
                         d.time,
                         d.kinetic_energy,
                         d.strain_energy,
                         pot,
                         e,
                         overlap,
                         double(d.contacts),
                         d.unbalanced_ratio});
            out.ts.push_back(d.time);
            out.energy.push_back(e);
            out.ratio_series.push_back(floor_sum * floor_km / weight);
            progress.update(sim, sim.time() / duration_);
          }
        return out;
      }

      /// Phase 4: the creep and the energy against Kelvin's constant-force creep, in the
      /// summary and the plots.
      void
      report(const RunContext      &ctx,
             const dem::Simulation &sim,
             const CriticalStep    &step,
             const CreepRecords    &r,
             double                 dt_over_tau_trapezoidal,
             Summary               &summary) const
      {
        const auto  &un            = std::get<dem::KelvinLaw>(dem_.ball_law).normal;
        const double tr            = un.ck / un.kk; // retardation time of constant-force creep
        const double ratio_relaxed = (un.km + un.kk) / un.kk;
        const double ratio_final   = r.overlap_settled > 0 ? r.overlap_last / r.overlap_settled : 0;
        const double t_settled = r.t_settled, e_scale = r.e_scale;
        const double floor_settled = r.floor_settled, floor_last = r.floor_last;
        const double e_max_increase = r.e_max_increase;
        const double dt_crit = step.engine, dt_expected = step.from_km;
        // Constant-force Kelvin creep, c(t) = (K_m/K_k)(1 - exp(-t/t_r)). A contact loaded at
        // s in [0, t_settled] has the ratio (1 + c(T - s))/(1 + c(t_settled - s)) at the end T
        // against the settled record: between the two bounds s = 0 (loaded at the start, the
        // most creep already in the reference) and s = t_settled (loaded at the reference).
        auto         creep      = [&](double t) { return un.km / un.kk * (1 - std::exp(-t / tr)); };
        const double T          = sim.time();
        const double ratio_low  = t_settled >= 0 ? (1 + creep(T)) / (1 + creep(t_settled)) : 0;
        const double ratio_high = t_settled >= 0 ? 1 + creep(T - t_settled) : 0;
        const double e0 = r.energy.front(), e1 = r.energy.back();
        summary.set("balls", sim.total_balls());
        summary.set("steps", static_cast<long>(sim.step()));
        summary.set("time_step_s", sim.time_step());
        summary.set("critical_time_step_s", dt_crit);
        summary.set("critical_time_step_from_km_s", dt_expected);
        summary.set("critical_time_step_from_relaxed_s", step.from_relaxed);
        summary.set("critical_time_step_relative_error", std::abs(dt_crit / dt_expected - 1));
        summary.set("retardation_time_s", tr);
        summary.set("dt_over_tau_normal", sim.time_step() / un.tau());
        summary.set("dt_over_tau_trapezoidal_max", dt_over_tau_trapezoidal);
        summary.set("settled_time_s", t_settled);
        summary.set("mean_overlap_settled_m", r.overlap_settled);
        summary.set("mean_overlap_final_m", r.overlap_last);
        // The floor contacts, against the instantaneous value W/K_m: the clean measure.
        summary.set("mean_overlap_ratio_final", floor_last);
        summary.set("mean_overlap_ratio_settled", floor_settled);
        summary.set("mean_overlap_ratio_creep_low_floor", 1 + creep(T - t_settled));
        summary.set("mean_overlap_ratio_creep_high_floor", 1 + creep(T));
        // All contacts, against the settled record (also sees contacts appearing as the pile
        // compacts, which lowers the mean).
        summary.set("mean_overlap_ratio_all_contacts_final", ratio_final);
        summary.set("mean_overlap_ratio_relaxed", ratio_relaxed);
        summary.set("mean_overlap_ratio_all_contacts_creep_low", ratio_low);
        summary.set("mean_overlap_ratio_all_contacts_creep_high", ratio_high);
        summary.set("mean_overlap_ratio_min_increase", r.min_ratio_increase);
        summary.set("energy_initial_J", e0);
        summary.set("energy_final_J", e1);
        summary.set("energy_dissipated_J", e0 - e1);
        summary.set("energy_scale_J", e_scale);
        // Increases between records, relative to the largest kinetic + strain energy of the
        // run (the potential energy is an offset and would hide them).
        summary.set("energy_max_increase_J", e_max_increase);
        summary.set("energy_max_increase_relative", e_max_increase / e_scale);
        summary.set("energy_max_increase_settled_relative", r.e_max_increase_settled / e_scale);
        summary.set("unbalanced_ratio_final", sim.diagnostics().unbalanced_ratio);
        ctx.pcout << "kelvin_pile: settled at t = " << t_settled << " s, mean overlap ratio "
                  << ratio_final << " (Kelvin creep " << ratio_low << " to " << ratio_high
                  << "); floor overlap K_m/W " << floor_settled << " -> " << floor_last
                  << " (Kelvin creep " << 1 + creep(T - t_settled) << " to " << 1 + creep(T)
                  << ", relaxed " << ratio_relaxed << "); energy " << e0 << " -> " << e1
                  << " J, largest increase between records " << e_max_increase / e_scale
                  << " of the kinetic + strain scale" << std::endl;
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          {
            const auto         &ts = r.ts;
            std::vector<double> e_rel;
            for (const double e : r.energy)
              e_rel.push_back(e - e1);
            write_svg_plot(ctx.output_dir / "overlap_ratio.svg",
                           {"Kelvin pile: floor overlap / instantaneous (W/K_m)", "t (s)", "ratio"},
                           {{"cairn", ts, r.ratio_series},
                            {"relaxed (K_m+K_k)/K_k",
                             {ts.front(), ts.back()},
                             {ratio_relaxed, ratio_relaxed},
                             false,
                             true}});
            write_svg_plot(ctx.output_dir / "energy.svg",
                           {"Kelvin pile: total energy above its final value",
                            "t (s)",
                            "E - E_final (J)",
                            false,
                            true},
                           {{"kinetic + springs + gravity", ts, e_rel}});
          }
      }

      /// Surface gap between two balls, minimum image along the periodic x axis.
      static double
      gap(const dem::Balls::Record &a, const dem::Balls::Record &b, double width)
      {
        dem::Vec2 d = b.x - a.x;
        d.x() -= width * std::round(d.x() / width);
        return d.norm() - a.radius - b.radius;
      }

      /// Mean overlap over the touching ball-ball and ball-floor contacts (brute force).
      static void
      mean_overlap(const std::vector<dem::Balls::Record> &b,
                   double                                 width,
                   double                                &mean,
                   long                                  &count)
      {
        double sum = 0;
        count      = 0;
        for (std::size_t i = 0; i < b.size(); ++i)
          {
            for (std::size_t j = i + 1; j < b.size(); ++j)
              if (const double h = gap(b[i], b[j], width); h < 0)
                sum -= h, ++count;
            if (b[i].x.y() < b[i].radius)
              sum += b[i].radius - b[i].x.y(), ++count;
          }
        mean = count > 0 ? sum / count : 0;
      }

      DemConfig     dem_;
      long          cols_ = 0, rows_ = 0;
      double        rmin_ = 0, rmax_ = 0, rho_ = 0, gap_ = 0, duration_ = 0, settled_ = 0;
      std::uint64_t seed_ = 0;
    };
  } // namespace

  namespace
  {
    const SceneRegistration
      registration("kelvin_pile",
                   "gravity pile with Kelvin contacts creeping to its relaxed state",
                   make_scene<KelvinPileScene>);
  } // namespace
} // namespace cairn
