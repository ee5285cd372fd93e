// A disc on an inclined wall. References (rigid disc, Coulomb friction):
//  - rotation fixed, tan(theta) < mu: it sticks, a = 0;
//  - rotation fixed, tan(theta) > mu: it slides, a = g (sin theta - mu cos theta);
//  - rotation free, mu >= tan(theta)/3: it rolls without slip, a = (2/3) g sin theta
//    (I = m R^2 / 2);
//  - rotation free, mu < tan(theta)/3: it slides while spinning, a = g (sin theta - mu cos theta).
// The disc starts at rest, on the wall with the static overlap m g cos(theta) / k_n, so the
// normal spring starts in equilibrium. The measured acceleration is the least-squares fit of
// s(t) = s0 + v0 t + a t^2 / 2 to the downhill displacement.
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
    class InclineScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        DemDefaults d;
        d.normal_stiffness = 1e8;
        d.shear_stiffness  = 1e8;
        d.friction         = 0.5;
        d.local_damping    = 0;
        d.gravity          = "0, -9.81";
        declare_dem_parameters(prm, d);
        prm.enter_subsection("Incline");
        prm.declare_entry("angle",
                          "20",
                          dealii::Patterns::Double(),
                          "Inclination of the wall from horizontal (degrees).");
        prm.declare_entry("radius", "0.1", dealii::Patterns::Double(), "m");
        prm.declare_entry("density", "2700", dealii::Patterns::Double(), "kg/m^3");
        prm.declare_entry("fix rotation",
                          "false",
                          dealii::Patterns::Bool(),
                          "Hold the disc's rotation at zero (it can then only stick or slide).");
        prm.declare_entry("duration", "0.5", dealii::Patterns::Double(), "Simulated time (s).");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        if (!std::holds_alternative<dem::LinearLaw>(dem_.ball_law))
          throw InputError("Contact/model: the incline reference is for the linear law, got " +
                           dem::model_name(dem_.ball_law));
        prm.enter_subsection("Incline");
        angle_    = prm.get_double("angle");
        radius_   = prm.get_double("radius");
        density_  = prm.get_double("density");
        fix_      = prm.get_bool("fix rotation");
        duration_ = prm.get_double("duration");
        prm.leave_subsection();
        if (!(angle_ >= 0 && angle_ < 90))
          throw InputError("Incline/angle: must be in [0, 90) degrees, got " +
                           std::to_string(angle_));
        require_positive("Incline/radius", radius_);
        require_positive("Incline/density", density_);
        require_positive("Incline/duration", duration_);
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        const Slope slope = make_slope();
        dem::Wall   wall;
        wall.p0              = -2 * radius_ * slope.down;
        wall.p1              = (slope.length + 2 * radius_) * slope.down;
        const auto      ball = place_disc(slope, wall.inward_normal());
        dem::Simulation sim(ctx.comm, domain(slope), dem_.sim, dem_.ball_law, dem_.wall_law);
        sim.add_wall(wall);
        sim.add_ball(ball);
        sim.setup();
        const Reference ref     = reference(slope);
        const Descent   descent = descend(ctx, sim, ball.x, slope, ref);
        report(ctx, summary, sim, slope, ref, descent);
      }

    private:
      /// The wall's inclination, the wall law's constants and the length the disc can travel.
      struct Slope
      {
        double    th, g, mu, kn;
        dem::Vec2 down; ///< downhill along the wall
        double    length;
      };
      Slope
      make_slope() const
      {
        Slope s;
        s.th     = angle_ * M_PI / 180;
        s.g      = dem_.sim.gravity.norm();
        s.mu     = std::get<dem::LinearLaw>(dem_.wall_law).mu;
        s.kn     = std::get<dem::LinearLaw>(dem_.wall_law).kn;
        s.down   = dem::Vec2(std::cos(s.th), -std::sin(s.th));
        s.length = 0.5 * s.g * duration_ * duration_ + 10 * radius_;
        return s;
      }

      /// The disc at rest on the wall with its static overlap m g cos(theta) / k_n.
      dem::Balls::Record
      place_disc(const Slope &s, const dem::Vec2 &normal) const
      {
        auto         ball     = dem::Simulation::make_ball(0, dem::Vec2::Zero(), radius_, density_);
        const double overlap0 = ball.mass * s.g * std::cos(s.th) / s.kn;
        ball.x                = (radius_ - overlap0) * normal;
        if (fix_)
          ball.fixity |= dem::dof_rotation;
        return ball;
      }

      dem::Domain
      domain(const Slope &s) const
      {
        dem::Domain domain;
        domain.lo = dem::Vec2(-4 * radius_, -s.length - 4 * radius_);
        domain.hi = dem::Vec2(s.length + 4 * radius_, 4 * radius_);
        return domain;
      }

      /// The rigid disc's regime and acceleration (the references at the top of this file).
      struct Reference
      {
        std::string regime;
        double      a;
      };
      Reference
      reference(const Slope &s) const
      {
        const double th = s.th, g = s.g, mu = s.mu;
        if (fix_)
          return {std::tan(th) < mu ? "stick" : "slide",
                  std::tan(th) < mu ? 0 : g * (std::sin(th) - mu * std::cos(th))};
        if (mu >= std::tan(th) / 3)
          return {"roll", 2.0 / 3.0 * g * std::sin(th)};
        return {"slide and spin", g * (std::sin(th) - mu * std::cos(th))};
      }

      /// The run: the downhill displacement s(t) sampled for the plot, and the normal
      /// equations of the least-squares fit s = c0 + c1 t + c2 t^2 over all steps.
      struct Descent
      {
        std::vector<double> ts, ss, sa; ///< t, s and the analytic a t^2 / 2 of the samples
        double              M[3][3] = {}, rhs[3] = {};
      };
      Descent
      descend(const RunContext &ctx,
              dem::Simulation  &sim,
              const dem::Vec2  &x0,
              const Slope      &slope,
              const Reference  &ref) const
      {
        CsvWriter           history(ctx.output_dir / "history.csv",
                          {"t", "downhill_m", "downhill_analytic_m", "omega"},
                          ctx.comm);
        const std::uint64_t steps = std::ceil(duration_ / sim.time_step());
        const std::uint64_t every = std::max<std::uint64_t>(1, steps / 400);
        Descent             d;
        for (std::uint64_t k = 0; k < steps; ++k)
          {
            sim.cycle(1);
            const auto all = sim.gather_balls();
            double     s = 0, w = 0;
            if (!all.empty())
              {
                s = (all[0].x - x0).dot(slope.down);
                w = all[0].omega;
              }
            MPI_Bcast(&s, 1, MPI_DOUBLE, 0, ctx.comm);
            const double t = sim.time(), p[3] = {1, t, t * t};
            for (int i = 0; i < 3; ++i)
              {
                d.rhs[i] += p[i] * s;
                for (int j = 0; j < 3; ++j)
                  d.M[i][j] += p[i] * p[j];
              }
            if (k % every == 0)
              {
                history.row({t, s, 0.5 * ref.a * t * t, w});
                d.ts.push_back(t);
                d.ss.push_back(s);
                d.sa.push_back(0.5 * ref.a * t * t);
              }
          }
        return d;
      }

      /// a = 2 c2 of the least-squares fit, the 3x3 normal equations solved by Cramer's rule.
      static double
      fitted_acceleration(const Descent &d)
      {
        auto det3 = [](const double A[3][3]) {
          return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                 A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                 A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
        };
        double A2[3][3];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            A2[i][j] = j == 2 ? d.rhs[i] : d.M[i][j];
        return 2 * det3(A2) / det3(d.M);
      }

      void
      report(const RunContext      &ctx,
             Summary               &summary,
             const dem::Simulation &sim,
             const Slope           &slope,
             const Reference       &ref,
             const Descent         &d) const
      {
        const double g = slope.g, th = slope.th;
        const double a   = fitted_acceleration(d);
        const double err = std::abs(a - ref.a) / (g * std::sin(th) > 0 ? g * std::sin(th) : g);
        ctx.pcout << "incline: " << ref.regime << ", a = " << a << " m/s^2 (analytic " << ref.a
                  << "), error " << err << " of g sin(theta)" << std::endl;
        summary.set("regime", ref.regime);
        summary.set("acceleration_m_s2", a);
        summary.set("acceleration_analytic_m_s2", ref.a);
        summary.set("acceleration_error_over_g_sin_theta", err);
        summary.set("time_step_s", sim.time_step());
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          write_svg_plot(ctx.output_dir / "downhill.svg",
                         {"Disc on an incline (" + ref.regime + ")",
                          "t (s)",
                          "downhill displacement (m)"},
                         {{"cairn", d.ts, d.ss}, {"analytic", d.ts, d.sa, false, true}});
      }

      DemConfig dem_;
      double    angle_ = 0, radius_ = 0, density_ = 0, duration_ = 0;
      bool      fix_ = false;
    };
  } // namespace

  namespace
  {
    const SceneRegistration registration("incline",
                                         "a disc on an inclined wall: sticking, sliding, rolling",
                                         make_scene<InclineScene>);
  } // namespace
} // namespace cairn
