// Two balls colliding head-on. Reference: the linear spring (and dashpot)
// oscillator of the reduced mass m* = m1 m2 / (m1 + m2):
//   omega_0 = sqrt(k_n / m*), beta = critical damping ratio of the normal dashpot,
//   contact duration T = pi / (omega_0 sqrt(1 - beta^2)),
//   restitution e = exp(-beta pi / sqrt(1 - beta^2))   (e = 1 undamped).
// The dashpot acts while the balls overlap and may pull near the end of the contact (the
// classical Kelvin-Voigt contact, PFC's full viscous damping), which is what these formulas
// assume.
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
    class CollisionScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        DemDefaults d;
        d.normal_stiffness = 1e7;
        d.shear_stiffness  = 0;
        d.friction         = 0;
        d.local_damping    = 0;
        declare_dem_parameters(prm, d);
        prm.enter_subsection("Collision");
        prm.declare_entry("radius 1", "0.1", dealii::Patterns::Double(), "m");
        prm.declare_entry("radius 2", "0.1", dealii::Patterns::Double(), "m");
        prm.declare_entry("density", "2700", dealii::Patterns::Double(), "kg/m^3");
        prm.declare_entry("approach speed",
                          "1",
                          dealii::Patterns::Double(),
                          "Relative speed before the contact (m/s); each ball moves at "
                          "half of it toward the other.");
        prm.declare_entry("domain half width",
                          "0",
                          dealii::Patterns::Double(),
                          "Half width of the (non-periodic) domain box (m); 0 = automatic.");
        prm.declare_entry("steps per contact",
                          "2000",
                          dealii::Patterns::Integer(10),
                          "Time step = analytic contact duration / this, unless "
                          "Time stepping/time step is set.");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        if (!std::holds_alternative<dem::LinearLaw>(dem_.ball_law))
          throw InputError("Contact/model: the collision reference is for the linear law, got " +
                           dem::model_name(dem_.ball_law));
        prm.enter_subsection("Collision");
        r1_   = prm.get_double("radius 1");
        r2_   = prm.get_double("radius 2");
        rho_  = prm.get_double("density");
        v0_   = prm.get_double("approach speed");
        per_  = prm.get_integer("steps per contact");
        half_ = prm.get_double("domain half width");
        prm.leave_subsection();
        require_positive("Collision/radius 1", r1_);
        require_positive("Collision/radius 2", r2_);
        require_positive("Collision/density", rho_);
        require_positive("Collision/approach speed", v0_);
        if (dem_.sim.viscous_normal >= 1)
          throw InputError("Damping/viscous normal ratio: must be below 1 for a bounce, got " +
                           std::to_string(dem_.sim.viscous_normal));
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        const double kn = std::get<dem::LinearLaw>(dem_.ball_law).kn;
        const double m1 = rho_ * M_PI * r1_ * r1_, m2 = rho_ * M_PI * r2_ * r2_;
        const double mstar = m1 * m2 / (m1 + m2);
        const double beta  = dem_.sim.viscous_normal;
        const double w0    = std::sqrt(kn / mstar);
        const double T     = M_PI / (w0 * std::sqrt(1 - beta * beta));
        const double e     = std::exp(-beta * M_PI / std::sqrt(1 - beta * beta));
        if (dem_.sim.time_step == 0)
          dem_.sim.time_step = T / per_;

        // Start with a gap that closes in 50 steps.
        const double gap = 50 * dem_.sim.time_step * v0_;
        dem::Domain  domain;
        domain.lo = dem::Vec2(-10 * (r1_ + r2_) - gap, -5 * (r1_ + r2_));
        domain.hi = -domain.lo;
        if (half_ > 0)
          {
            domain.lo = dem::Vec2(-half_, -half_);
            domain.hi = dem::Vec2(half_, half_);
          }
        dem::Simulation sim(ctx.comm, domain, dem_.sim, dem_.ball_law, dem_.wall_law);
        auto            a = dem::Simulation::make_ball(0, dem::Vec2(-r1_ - gap / 2, 0), r1_, rho_);
        auto            b = dem::Simulation::make_ball(1, dem::Vec2(r2_ + gap / 2, 0), r2_, rho_);
        // Velocities inversely proportional to mass: zero total momentum.
        a.v = dem::Vec2(v0_ * m2 / (m1 + m2), 0);
        b.v = dem::Vec2(-v0_ * m1 / (m1 + m2), 0);
        sim.add_ball(a);
        sim.add_ball(b);
        sim.setup();

        CsvWriter           history(ctx.output_dir / "history.csv",
                          {"t", "overlap", "relative_velocity", "kinetic_J"},
                          ctx.comm);
        std::vector<double> ts, overlaps;
        // Overlap and relative velocity from the gathered balls, every step.
        double              t_start = -1, t_end = -1, prev_overlap = -1, prev_t = 0, v_after = 0;
        const std::uint64_t max_steps = 100 + 4 * per_;
        for (std::uint64_t s = 0; s < max_steps; ++s)
          {
            sim.cycle(1);
            const auto all     = sim.gather_balls();
            double     vals[3] = {0, 0, 0};
            if (!all.empty())
              {
                vals[0] = r1_ + r2_ - (all[1].x - all[0].x).norm();
                vals[1] = all[1].v.x() - all[0].v.x();
                vals[2] = sim.diagnostics().kinetic_energy;
              }
            MPI_Bcast(vals, 3, MPI_DOUBLE, 0, ctx.comm);
            const double ov = vals[0], t = sim.time();
            // Positions are at t, velocities at t - dt/2.
            if (prev_overlap <= 0 && ov > 0 && t_start < 0)
              t_start = prev_t + (t - prev_t) * (-prev_overlap) / (ov - prev_overlap);
            if (prev_overlap > 0 && ov <= 0 && t_start >= 0 && t_end < 0)
              t_end = prev_t + (t - prev_t) * prev_overlap / (prev_overlap - ov);
            if (t_end > 0 && t > t_end + 5 * sim.time_step())
              {
                v_after = vals[1];
                break;
              }
            history.row({t, ov, vals[1], vals[2]});
            ts.push_back(t);
            overlaps.push_back(ov);
            prev_overlap = ov;
            prev_t       = t;
          }
        if (t_start < 0 || t_end < 0)
          throw std::runtime_error("collision: the balls did not separate within " +
                                   std::to_string(max_steps) + " steps");
        const double duration    = t_end - t_start;
        const double restitution = std::abs(v_after) / v0_;
        ctx.pcout << "collision: duration " << duration << " s (analytic " << T << "), restitution "
                  << restitution << " (analytic " << e << ")" << std::endl;
        summary.set("contact_duration_s", duration);
        summary.set("contact_duration_analytic_s", T);
        summary.set("contact_duration_relative_error", std::abs(duration / T - 1));
        summary.set("restitution", restitution);
        summary.set("restitution_analytic", e);
        summary.set("restitution_error", std::abs(restitution - e));
        summary.set("time_step_s", sim.time_step());

        // Analytic overlap: (v0/omega_d) exp(-beta w0 t) sin(omega_d t) during the contact.
        std::vector<double> ta, oa;
        const double        wd = w0 * std::sqrt(1 - beta * beta);
        for (int k = 0; k <= 200; ++k)
          {
            const double t = t_start + k * T / 200;
            ta.push_back(t);
            oa.push_back(v0_ / wd * std::exp(-beta * w0 * (t - t_start)) *
                         std::sin(wd * (t - t_start)));
          }
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          write_svg_plot(ctx.output_dir / "overlap.svg",
                         {"Head-on collision: overlap", "t (s)", "overlap (m)"},
                         {{"cairn", ts, overlaps}, {"analytic", ta, oa, false, true}});
      }

    private:
      DemConfig    dem_;
      double       r1_ = 0, r2_ = 0, rho_ = 0, v0_ = 0, half_ = 0;
      unsigned int per_ = 0;
    };
  } // namespace

  namespace
  {
    const SceneRegistration
      registration("collision",
                   "two balls colliding head-on: contact duration and restitution",
                   make_scene<CollisionScene>);
  } // namespace
} // namespace cairn
