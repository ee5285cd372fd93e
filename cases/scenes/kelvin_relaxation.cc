// The seed paper's verification (Wang et al. 2009, Fig. 2): two balls side by side,
// positions and rotations fixed, overlap u0 applied at t = 0 and held. Reference, the generalized
// Kelvin relaxation (REFERENCE.md 2.2):
//   f(t) = u0 [K_m K_k/(K_m+K_k) + K_m^2/(K_m+K_k) exp(-t/tau)],  tau = C_k/(K_m+K_k)
// (seed: K_m = K_k = 1e7 N/m, C_k = 1e7 N s/m, u0 = 0.05 m: f = 2.5e5 (1 + exp(-2t)) N).
// Shear relaxation: a tangential displacement u_s0 imposed in the first step (by turning the
// right ball, which moves its contact point along the tangent without changing the overlap),
// the same formula with the shear constants. Creep (mode = creep): the right ball is free to
// move along the line of centres under a constant force F0 (REFERENCE.md 2.2):
//   u(t) = F0/K_m + (F0/K_k)(1 - exp(-K_k t/C_k))   (+ F0 t / C_m for Burgers);
// it starts at the instantaneous state u = F0/K_m moving at the creep rate F0/C_k, so inertia
// adds no transient.
#include <deal.II/base/mpi.h>

#include <cmath>

#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "dem/error.h"

namespace cairn
{
  namespace
  {
    class KelvinRelaxationScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        DemDefaults d;
        d.model         = "kelvin";
        d.kelvin_km     = 1e7;
        d.kelvin_kk     = 1e7;
        d.kelvin_ck     = 1e7;
        d.friction      = 0.5;
        d.local_damping = 0;
        declare_dem_parameters(prm, d);
        prm.enter_subsection("Relaxation");
        prm.declare_entry("mode",
                          "relaxation",
                          dealii::Patterns::Selection("relaxation|creep"),
                          "relaxation: overlap (and shear displacement) held; creep: constant "
                          "force on the right ball.");
        prm.declare_entry("radius", "0.5", dealii::Patterns::Double(), "Ball radius (m).");
        prm.declare_entry("density",
                          "1",
                          dealii::Patterns::Double(),
                          "kg/m^3 (matters only for creep, where the right ball moves).");
        prm.declare_entry("overlap",
                          "0.05",
                          dealii::Patterns::Double(),
                          "Overlap u0 held in relaxation mode (m).");
        prm.declare_entry("shear displacement",
                          "0.01",
                          dealii::Patterns::Double(),
                          "Tangential displacement u_s0 imposed in the first step (m).");
        prm.declare_entry("creep force",
                          "2.5e5",
                          dealii::Patterns::Double(),
                          "Constant force F0 in creep mode (N).");
        prm.declare_entry("duration", "5", dealii::Patterns::Double(), "Simulated time (s).");
        prm.declare_entry("steps",
                          "5000",
                          dealii::Patterns::Integer(1),
                          "Steps over the duration in relaxation mode when Time stepping/time "
                          "step is 0 (both balls fixed: no critical step applies).");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        prm.enter_subsection("Relaxation");
        creep_    = prm.get("mode") == "creep";
        radius_   = prm.get_double("radius");
        density_  = prm.get_double("density");
        u0_       = prm.get_double("overlap");
        us0_      = prm.get_double("shear displacement");
        f0_       = prm.get_double("creep force");
        duration_ = prm.get_double("duration");
        steps_    = prm.get_integer("steps");
        prm.leave_subsection();
        if (std::holds_alternative<dem::LinearLaw>(dem_.ball_law))
          throw InputError("Contact/model: this scene needs a viscoelastic law (kelvin or "
                           "burgers), got linear");
        require_positive("Relaxation/radius", radius_);
        require_positive("Relaxation/density", density_);
        require_positive("Relaxation/overlap", u0_);
        require_non_negative("Relaxation/shear displacement", us0_);
        require_positive("Relaxation/creep force", f0_);
        require_positive("Relaxation/duration", duration_);
        if (u0_ >= radius_)
          throw InputError("Relaxation/overlap: must be below the radius");
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        // The constants of the chosen law (parse_parameters made sure it is viscoelastic).
        const auto &base   = std::holds_alternative<dem::KelvinLaw>(dem_.ball_law) ?
                               static_cast<const dem::viscoelastic_detail::ViscoelasticLawBase &>(
                               std::get<dem::KelvinLaw>(dem_.ball_law)) :
                               std::get<dem::BurgersLaw>(dem_.ball_law);
        integrator_        = base.integrator;
        const bool burgers = std::holds_alternative<dem::BurgersLaw>(dem_.ball_law);
        if (!creep_ && burgers)
          throw InputError("Relaxation/mode: the relaxation reference is for the kelvin model; "
                           "use mode = creep for burgers");
        if (!creep_ && dem_.sim.time_step == 0)
          dem_.sim.time_step = duration_ / steps_;
        const Reference ref{
          base.normal, base.shear, burgers, burgers ? 1.0 / base.normal.inv_cm : 0, f0_};

        dem::Domain domain;
        domain.lo = dem::Vec2(-4 * radius_, -4 * radius_);
        domain.hi = dem::Vec2(4 * radius_, 4 * radius_);
        dem::Simulation sim(ctx.comm, domain, dem_.sim, dem_.ball_law, dem_.wall_law);
        add_balls(sim, ref);
        sim.setup();
        const Records records = hold(ctx, sim, ref);
        report(ctx, sim, ref, records, summary);
      }

    private:
      /// The closed forms (REFERENCE.md 2.2) of the law's constants.
      struct Reference
      {
        const dem::ViscoelasticUnit &nrm, &shr; ///< the normal and shear units
        bool                         burgers;
        double                       cm; ///< the Burgers series dashpot; 0 for kelvin
        double                       f0; ///< the creep force

        /// The force of a unit under a displacement u0 held from t = 0.
        static double
        relaxation(const dem::ViscoelasticUnit &u, double u0, double t)
        {
          const double tau = u.ck / (u.km + u.kk);
          return u0 *
                 (u.km * u.kk / (u.km + u.kk) + u.km * u.km / (u.km + u.kk) * std::exp(-t / tau));
        }
        /// The normal displacement under the force f0 held from t = 0.
        double
        creep(double t) const
        {
          return f0 / nrm.km + f0 / nrm.kk * (1 - std::exp(-nrm.kk * t / nrm.ck)) +
                 (burgers ? f0 * t / cm : 0.0);
        }
      };

      /// What the run records: the plots' series and the errors.
      struct Records
      {
        std::vector<double> ts, fn, fa, fs, fsa;
        double              max_err = 0, max_err_shear = 0, last_fn = 0, last_value = 0;
      };

      /// Phase 1: the two balls side by side, overlapping by u0 (relaxation; turned during
      /// the first step for the shear displacement) or by f0/K_m and pushed by f0 (creep).
      void
      add_balls(dem::Simulation &sim, const Reference &ref) const
      {
        const dem::ViscoelasticUnit &nrm     = ref.nrm;
        const bool                   burgers = ref.burgers;
        const double                 cm      = ref.cm;
        const double                 R       = radius_;
        const double                 u_start = creep_ ? f0_ / nrm.km : u0_;
        auto a   = dem::Simulation::make_ball(0, dem::Vec2(-R + 0.5 * u_start, 0), R, density_);
        auto b   = dem::Simulation::make_ball(1, dem::Vec2(R - 0.5 * u_start, 0), R, density_);
        a.fixity = dem::dof_all;
        b.fixity = creep_ ? (dem::dof_y | dem::dof_rotation) : dem::dof_all;
        if (creep_)
          {
            b.f_ext = dem::Vec2(-f0_, 0);
            // The creep rate at t = 0.
            b.v = dem::Vec2(-(f0_ / nrm.ck + (burgers ? f0_ / cm : 0.0)), 0);
          }
        else if (us0_ > 0)
          {
            // Turn b during the first step: du_s = -omega_b d_b dt = u_s0 (forces.h).
            const double db = R - 0.5 * u0_;
            b.omega         = -us0_ / (db * dem_.sim.time_step);
          }
        sim.add_ball(a);
        sim.add_ball(b);
      }

      /// Phase 2: the displacement (relaxation) or the force (creep) held for
      /// `Relaxation/duration`, one step at a time against the closed form; history.csv.
      Records
      hold(const RunContext &ctx, dem::Simulation &sim, const Reference &reference) const
      {
        const dem::ViscoelasticUnit &nrm = reference.nrm, &shr = reference.shr;
        const auto                   relaxation = &Reference::relaxation;
        const auto                   creep      = [&](double t) { return reference.creep(t); };
        const double                 R          = radius_;
        const std::uint64_t          n          = std::llround(duration_ / sim.time_step());
        const std::uint64_t          every      = std::max<std::uint64_t>(1, n / 500);
        std::vector<std::string>     cols       = {"t",
                                                   "normal_force",
                                                   "shear_force",
                                                   "normal_force_analytic"};
        if (creep_)
          cols = {"t", "normal_force", "shear_force", "overlap", "overlap_analytic"};
        else
          cols.push_back("shear_force_analytic");
        CsvWriter history(ctx.output_dir / "history.csv", cols, ctx.comm);
        Records   r;
        auto     &ts = r.ts, &fn = r.fn, &fa = r.fa, &fs = r.fs, &fsa = r.fsa;
        double   &max_err = r.max_err, &max_err_shear = r.max_err_shear, &last_fn = r.last_fn,
               &last_value = r.last_value;
        for (std::uint64_t k = 0; k <= n; ++k)
          {
            sim.cycle(1);
            if (k == 0 && !creep_)
              sim.prescribe_velocity(1, dem::dof_rotation, dem::Vec2::Zero(), 0.0);
            const double    t      = sim.time() - sim.time_step(); // forces are those of t_k
            const dem::Vec2 F      = sim.contact_force(1);
            const double    normal = F.x(), shear = F.y();
            double          value, ref;
            if (creep_)
              {
                const auto all = sim.gather_balls();
                double     ov  = 0;
                if (!all.empty())
                  ov = 2 * R - (all[1].x - all[0].x).norm();
                MPI_Bcast(&ov, 1, MPI_DOUBLE, 0, ctx.comm);
                // The positions are those of t + dt.
                value = ov;
                ref   = creep(t + sim.time_step());
              }
            else
              {
                value = normal;
                ref   = relaxation(nrm, u0_, t);
                if (us0_ > 0)
                  max_err_shear = std::max(max_err_shear,
                                           std::abs(std::abs(shear) - relaxation(shr, us0_, t)) /
                                             relaxation(shr, us0_, t));
              }
            max_err    = std::max(max_err, std::abs(value - ref) / std::abs(ref));
            last_fn    = normal;
            last_value = value;
            if (k % every == 0 || k == n)
              {
                if (creep_)
                  history.row({t, normal, shear, value, ref});
                else
                  history.row({t, normal, shear, ref, -relaxation(shr, us0_, t)});
                ts.push_back(t);
                fn.push_back(value);
                fa.push_back(ref);
                fs.push_back(std::abs(shear));
                fsa.push_back(creep_ ? 0 : relaxation(shr, us0_, t));
              }
          }
        return r;
      }

      /// Phase 3: the errors against the closed form in the summary; the plot.
      void
      report(const RunContext      &ctx,
             const dem::Simulation &sim,
             const Reference       &reference,
             const Records         &r,
             Summary               &summary) const
      {
        const dem::ViscoelasticUnit &nrm     = reference.nrm;
        const double                 max_err = r.max_err, max_err_shear = r.max_err_shear;
        const auto                  &ts = r.ts, &fn = r.fn, &fa = r.fa, &fs = r.fs, &fsa = r.fsa;
        summary.set("contact_model", dem::model_name(dem_.ball_law));
        summary.set("mode", creep_ ? "creep" : "relaxation");
        summary.set("integrator",
                    integrator_ == dem::ViscoelasticIntegrator::exponential ? "exponential" :
                                                                              "trapezoidal");
        summary.set("time_step_s", sim.time_step());
        summary.set("tau_s", nrm.ck / (nrm.km + nrm.kk));
        summary.set("max_relative_error", max_err);
        if (creep_)
          {
            summary.set("final_overlap_m", r.last_value);
            summary.set("final_overlap_analytic_m", reference.creep(duration_ + sim.time_step()));
          }
        else
          {
            summary.set("final_normal_force_N", r.last_fn);
            summary.set("relaxed_force_analytic_N", u0_ * nrm.km * nrm.kk / (nrm.km + nrm.kk));
            summary.set("max_relative_error_shear", max_err_shear);
          }
        ctx.pcout << "kelvin_relaxation: " << (creep_ ? "creep" : "relaxation")
                  << ", max relative error " << max_err << ", shear " << max_err_shear << std::endl;
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          {
            if (creep_)
              write_svg_plot(ctx.output_dir / "creep.svg",
                             {"Creep under a constant force", "t (s)", "overlap (m)"},
                             {{"cairn", ts, fn}, {"analytic", ts, fa, false, true}});
            else
              write_svg_plot(ctx.output_dir / "relaxation.svg",
                             {"Relaxation of a generalized Kelvin contact (seed Fig. 2)",
                              "t (s)",
                              "contact force (N)"},
                             {{"normal, cairn", ts, fn},
                              {"normal, analytic", ts, fa, false, true},
                              {"|shear|, cairn", ts, fs},
                              {"shear, analytic", ts, fsa, false, true}});
          }
      }

    private:
      DemConfig     dem_;
      bool          creep_  = false;
      double        radius_ = 0, density_ = 0, u0_ = 0, us0_ = 0, f0_ = 0, duration_ = 0;
      std::uint64_t steps_                    = 0;
      dem::ViscoelasticIntegrator integrator_ = dem::ViscoelasticIntegrator::exponential;
    };
  } // namespace

  namespace
  {
    const SceneRegistration
      registration("kelvin_relaxation",
                   "two balls: Kelvin/Burgers relaxation and creep (seed Fig. 2)",
                   make_scene<KelvinRelaxationScene>);
  } // namespace
} // namespace cairn
