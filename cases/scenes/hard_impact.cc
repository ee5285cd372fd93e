// Fast impact: a ball hits a wall or a bonded slab at a speed that makes it
// move a set fraction f of its radius per step, so that a contact gains about f R of overlap
// in one step at the default (automatic) step.
//
// What the engine does: the blow-up guard step also checks the distance each ball moves per
// step against Time stepping/impact fraction (default 0.1) x its radius, and stops the run
// with one line naming the ball, the step, the distance, the speed and the step (exit 1):
// f = 0.2 is refused. With that check switched off (impact fraction = 0), or for slower
// balls, the scene measures that nothing tunnels: the ball's centre never passes the wall
// line or the slab's top row, and it rebounds; walls are one-sided over their length
// (walls.h) and the Verlet list is checked every step, so no contact is missed at any speed
// below the blow-up guard (guard fraction, 0.5 R per step).
//
// References: an undamped linear contact with a wall (normal impact): the largest overlap is
// v sqrt(m/k_n) and the rebound speed equals the impact speed (restitution 1); the same impact
// at a 10 times smaller step (same speed) is the discrete reference.
#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>

#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "dem/error.h"

namespace cairn
{
  namespace
  {
    using dem::Vec2;

    class HardImpactScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        DemDefaults d;
        d.normal_stiffness = 1e8;
        d.shear_stiffness  = 5e7;
        d.friction         = 0.5;
        d.local_damping    = 0;
        declare_dem_parameters(prm, d);
        prm.enter_subsection("Impact");
        prm.declare_entry("target",
                          "wall",
                          dealii::Patterns::Selection("wall|slab"),
                          "A floor wall, or a bonded slab of balls (bottom row fixed).");
        prm.declare_entry("radius", "0.01", dealii::Patterns::Double(), "All balls (m).");
        prm.declare_entry("density", "2650", dealii::Patterns::Double(), "kg/m^3");
        prm.declare_entry("overlap per step",
                          "0.2",
                          dealii::Patterns::Double(),
                          "f: the impact speed is f R / dt (dt the engine's step at setup).");
        prm.declare_entry("step divisor",
                          "1",
                          dealii::Patterns::Double(),
                          "Run at the automatic step divided by this, at the same speed (the "
                          "reference at a smaller step).");
        prm.declare_entry("slab columns", "11", dealii::Patterns::Integer(3), "");
        prm.declare_entry("slab rows", "3", dealii::Patterns::Integer(1), "");
        prm.declare_entry("bond modulus",
                          "1e8",
                          dealii::Patterns::Double(),
                          "Ebar (Pa) of the slab's bonds (kbar_n A = Ebar, equal balls).");
        prm.declare_entry("bond strength",
                          "1e300",
                          dealii::Patterns::Double(),
                          "Tensile and shear strength of the slab's bonds (Pa).");
        prm.declare_entry("contact durations",
                          "6",
                          dealii::Patterns::Double(),
                          "Run time after the impact, in contact durations pi sqrt(m/k_n).");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        if (!std::holds_alternative<dem::LinearLaw>(dem_.ball_law))
          throw InputError("Contact/model: the impact references are for the linear law");
        prm.enter_subsection("Impact");
        target_    = prm.get("target");
        R_         = prm.get_double("radius");
        rho_       = prm.get_double("density");
        f_         = prm.get_double("overlap per step");
        divisor_   = prm.get_double("step divisor");
        cols_      = prm.get_integer("slab columns");
        rows_      = prm.get_integer("slab rows");
        modulus_   = prm.get_double("bond modulus");
        strength_  = prm.get_double("bond strength");
        durations_ = prm.get_double("contact durations");
        prm.leave_subsection();
        require_positive("Impact/radius", R_);
        require_positive("Impact/density", rho_);
        require_positive("Impact/overlap per step", f_);
        require_positive("Impact/bond modulus", modulus_);
        require_positive("Impact/contact durations", durations_);
        if (!(divisor_ >= 1))
          throw InputError("Impact/step divisor: must be at least 1");
        if (dem_.sim.time_step > 0)
          throw InputError("Time stepping/time step: must be 0 (automatic) in this scene");
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        if (dealii::Utilities::MPI::n_mpi_processes(ctx.comm) != 1)
          throw InputError("hard_impact: runs on one rank");
        const bool   slab = target_ == "slab";
        const double L = 2 * R_, h = L * std::sqrt(3.0) / 2;
        dem::Domain  domain;
        domain.lo = Vec2(-12 * R_, -(rows_ + 2) * h - 2 * R_);
        domain.hi = Vec2(cols_ * L + 12 * R_, 40 * R_);
        // First the step the engine chooses with the impactor at rest above the target.
        const double              dt_auto = automatic_step(ctx, domain);
        const double              v       = f_ * R_ / dt_auto;
        dem::SimulationParameters p       = dem_.sim;
        if (divisor_ > 1)
          p.time_step = dt_auto / divisor_;
        dem::Simulation sim(ctx.comm, domain, p, dem_.ball_law, dem_.wall_law);
        add_target(sim);
        // start 2.5 steps (of the automatic step) above the first touch
        sim.add_ball(dem::Simulation::make_ball(
          impactor(), Vec2(x0(), y_touch() + 2.5 * v * dt_auto), R_, rho_));
        sim.setup();
        long bonds = 0;
        if (slab)
          {
            dem::ParallelBondLaw bond;
            bond.modulus = modulus_;
            dem::BondStrengths s;
            s.tensile_mean = s.shear_mean = strength_;
            bonds                         = sim.install_bonds(bond, s, 1e-9 * R_);
          }
        const double dt          = sim.time_step();
        sim.balls().v[slot(sim)] = Vec2(0, -v);
        ctx.pcout << "hard_impact: " << target_ << ", R = " << R_ << " m, dt = " << dt
                  << " s (automatic " << dt_auto << " s), impact speed " << v
                  << " m/s = " << v * dt / R_ << " R per step" << std::endl;
        const Impact impact = hit(sim, v, dt_auto);
        report(ctx, sim, impact, v, dt_auto, bonds, summary);
      }

    private:
      /// The lowest centre height and the largest overlap of the impactor during the run.
      struct Impact
      {
        double        dt          = 0; ///< the time step at the start
        std::uint64_t n_steps     = 0;
        double        y_min       = HUGE_VAL;
        double        max_overlap = 0;
      };

      /// The impactor's id: after the slab's balls.
      dem::BallId
      impactor() const
      {
        return target_ == "slab" ? cols_ * rows_ : 0;
      }
      /// The impactor's x: above the slab's middle ball.
      double
      x0() const
      {
        return target_ == "slab" ? 0.5 * (cols_ - 1) * (2 * R_) : 0.0;
      }
      /// The impactor's centre height when it first touches: the target's surface line is
      /// y = 0, the wall or the centres of the slab's top row.
      double
      y_touch() const
      {
        return target_ == "slab" ? 2 * R_ : R_;
      }

      /// The target: a bonded slab (its bottom row fixed, its top row's centres at y = 0) or a
      /// floor wall at y = 0.
      void
      add_target(dem::Simulation &sim) const
      {
        const double L = 2 * R_, h = L * std::sqrt(3.0) / 2;
        if (target_ == "slab")
          for (long r = 0; r < rows_; ++r)
            for (long c = 0; c < cols_; ++c)
              {
                // rows shifted by R alternately; the top row (r = rows-1) at y = 0, the
                // impactor above its middle ball
                const long   k = rows_ - 1 - r;
                const double x = (c + 0.5 * (k % 2)) * L;
                auto b = dem::Simulation::make_ball(r * cols_ + c, Vec2(x, -k * h), R_, rho_);
                if (r == 0)
                  b.fixity = dem::dof_all;
                sim.add_ball(b);
              }
        else
          {
            dem::Wall floor;
            floor.p0 = Vec2(-10 * R_, 0);
            floor.p1 = Vec2(10 * R_, 0);
            sim.add_wall(floor);
          }
      }

      /// Phase 1: the step the engine chooses with the impactor at rest half a radius above
      /// its first touch.
      double
      automatic_step(const RunContext &ctx, const dem::Domain &domain) const
      {
        dem::Simulation probe(ctx.comm, domain, dem_.sim, dem_.ball_law, dem_.wall_law);
        add_target(probe);
        probe.add_ball(
          dem::Simulation::make_ball(impactor(), Vec2(x0(), y_touch() + 0.5 * R_), R_, rho_));
        probe.setup();
        return probe.time_step();
      }

      /// Where the impactor is in the balls of its rank.
      std::size_t
      slot(dem::Simulation &sim) const
      {
        const auto &b = sim.balls();
        for (std::size_t i = 0; i < b.n_owned; ++i)
          if (b.id[i] == impactor())
            return i;
        throw std::runtime_error("hard_impact: the impactor left the rank");
      }

      /// Phase 2: the impact at speed v and its rebound, Impact/durations contact times.
      Impact
      hit(dem::Simulation &sim, double v, double dt_auto) const
      {
        const bool   slab = target_ == "slab";
        const double m    = rho_ * M_PI * R_ * R_;
        const auto  &law  = std::get<dem::LinearLaw>(dem_.ball_law);
        const auto  &wlaw = std::get<dem::LinearLaw>(dem_.wall_law);
        auto        &b    = sim.balls();
        Impact       out;
        const double dt = out.dt = sim.time_step();
        const double t_contact   = M_PI * std::sqrt(m / (slab ? law.kn : wlaw.kn));
        const double T           = 2.5 * v * dt_auto / v + durations_ * t_contact;
        const auto   n_steps = out.n_steps = static_cast<std::uint64_t>(std::ceil(T / dt));
        double      &y_min = out.y_min, &max_overlap = out.max_overlap;
        for (std::uint64_t n = 0; n < n_steps; ++n)
          {
            sim.cycle(1);
            const std::size_t k = slot(sim);
            y_min               = std::min(y_min, b.x[k].y());
            double ov           = R_ - b.x[k].y(); // with the wall
            if (slab)
              {
                ov = 0;
                for (std::size_t j = 0; j < b.n_owned; ++j)
                  if (j != k)
                    ov = std::max(ov, 2 * R_ - (b.x[j] - b.x[k]).norm());
              }
            max_overlap = std::max(max_overlap, ov);
          }
        return out;
      }

      /// Phase 3: tunnelling, overlap and rebound in the summary.
      void
      report(const RunContext &ctx,
             dem::Simulation  &sim,
             const Impact     &impact,
             double            v,
             double            dt_auto,
             long              bonds,
             Summary          &summary) const
      {
        const bool          slab    = target_ == "slab";
        const double        m       = rho_ * M_PI * R_ * R_;
        const double        dt      = impact.dt;
        const auto         &wlaw    = std::get<dem::LinearLaw>(dem_.wall_law);
        const auto         &b       = sim.balls();
        const std::uint64_t n_steps = impact.n_steps;
        const double        y_min = impact.y_min, max_overlap = impact.max_overlap;
        const long broken       = sim.diagnostics().cracks_tension + sim.diagnostics().cracks_shear;
        const std::size_t k     = slot(sim);
        const double      y_end = b.x[k].y();
        const double      v_out = b.v[k].y();
        const bool        tunneled         = y_min < 0 || y_end < 0;
        const double      overlap_analytic = v * std::sqrt(m / wlaw.kn);
        summary.set("target", target_);
        summary.set("time_step_s", dt);
        summary.set("time_step_automatic_s", dt_auto);
        summary.set("impact_speed_m_s", v);
        summary.set("displacement_per_step_over_radius", v * dt / R_);
        summary.set("steps", static_cast<long>(n_steps));
        summary.set("bonds", bonds);
        summary.set("bonds_broken", broken);
        summary.set("min_centre_height_over_radius", y_min / R_);
        summary.set("final_centre_height_over_radius", y_end / R_);
        summary.set("tunneled", tunneled);
        summary.set("rebound_speed_m_s", v_out);
        summary.set("restitution", v_out / v);
        summary.set("max_overlap_over_radius", max_overlap / R_);
        summary.set("max_overlap_wall_analytic_over_radius", overlap_analytic / R_);
        summary.set("max_overlap_relative_error_wall",
                    slab ? 0.0 : std::abs(max_overlap / overlap_analytic - 1));
        ctx.pcout << "hard_impact: max overlap " << max_overlap / R_ << " R (wall analytic "
                  << overlap_analytic / R_ << " R), lowest centre " << y_min / R_
                  << " R above the target line, rebound " << v_out / v << " of the impact speed, "
                  << broken << " bonds broken, " << (tunneled ? "TUNNELED" : "no tunnelling")
                  << std::endl;
      }

      DemConfig   dem_;
      std::string target_;
      double R_ = 0, rho_ = 0, f_ = 0, divisor_ = 1, modulus_ = 0, strength_ = 0, durations_ = 0;
      long   cols_ = 0, rows_ = 0;
    };
  } // namespace

  namespace
  {
    const SceneRegistration
      registration("hard_impact",
                   "a fast ball hits a wall or a bonded slab: refused or no tunnelling",
                   make_scene<HardImpactScene>);
  } // namespace
} // namespace cairn
