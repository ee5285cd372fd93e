// Long run of an undamped contact oscillator: a ball pressed by a constant
// external force F0 onto a fixed ball of the same size, rotation fixed, released from an
// overlap delta0 + A (delta0 = F0/k_n the static overlap, A < delta0) so that it oscillates
// about equilibrium on the linear normal spring and the contact never opens. Optionally a
// tangential force F_t (below the friction limit at all times) loads the shear spring, whose
// incremental history must then persist over the whole run.
//
// References:
//  - Continuous: delta(t) = delta0 + A cos(omega t), omega = sqrt(k_n/m) (the partner is fixed).
//  - Central differences (leapfrog) solve x_{n+1} - 2 x_n + x_{n-1} = -(omega dt)^2 x_n
//    exactly by x_n = A cos(theta n), theta = 2 asin(omega dt/2), i.e. the known frequency
//    omega_num = (2/dt) asin(omega dt/2) (a relative shift of about -(omega dt)^2/24), if the
//    start is symmetric: v^{-1/2} = -a_0 dt/2. The scene sets that start after setup(), so the
//    run is compared step by step with the exact discrete solution (phase error of the
//    integrator itself: round-off only) and with the continuous one (the known shift).
//  - Energy: E_n = m |v_n|^2/2 + k_n (delta_n - delta0)^2/2 with v_n = (v_{n-1/2}+v_{n+1/2})/2
//    oscillates by O((omega dt)^2) of the oscillation energy and does not drift; leapfrog
//    conserves H_n = m v_{n+1/2}^2/2 + k_n eta_n eta_{n+1}/2 (eta = delta - delta0) exactly,
//    so its drift is round-off.
//  - Contact history: with F_t, the shear spring stretches to u_s = F_t/k_s on average; a reset
//    of the shear state (the contact closing and reopening, or history lost at a list rebuild)
//    would shift the mean tangential position by the displacement at the reset.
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
    class HardOscillatorScene : public Scene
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
        prm.enter_subsection("Oscillator");
        prm.declare_entry("radius", "0.1", dealii::Patterns::Double(), "Both balls (m).");
        prm.declare_entry("density", "2650", dealii::Patterns::Double(), "kg/m^3");
        prm.declare_entry("static overlap",
                          "1e-4",
                          dealii::Patterns::Double(),
                          "delta0 = F0/k_n (m): sets the pressing force F0.");
        prm.declare_entry("amplitude",
                          "0.5",
                          dealii::Patterns::Double(),
                          "A/delta0, below 1 so that the contact never opens.");
        prm.declare_entry("tangential load",
                          "0",
                          dealii::Patterns::Double(),
                          "F_t/(mu F0): a constant tangential force on the moving ball; the "
                          "shear force swings between 0 and 2 F_t, so below "
                          "(1 - amplitude)/2 it never slips.");
        prm.declare_entry("steps", "100000", dealii::Patterns::Integer(1), "Steps to run.");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        if (!std::holds_alternative<dem::LinearLaw>(dem_.ball_law))
          throw InputError("Contact/model: the oscillator reference is for the linear law, got " +
                           dem::model_name(dem_.ball_law));
        prm.enter_subsection("Oscillator");
        radius_ = prm.get_double("radius");
        rho_    = prm.get_double("density");
        delta0_ = prm.get_double("static overlap");
        amp_    = prm.get_double("amplitude");
        tload_  = prm.get_double("tangential load");
        steps_  = prm.get_integer("steps");
        prm.leave_subsection();
        require_positive("Oscillator/radius", radius_);
        require_positive("Oscillator/density", rho_);
        require_positive("Oscillator/static overlap", delta0_);
        require_positive("Oscillator/amplitude", amp_);
        require_non_negative("Oscillator/tangential load", tload_);
        if (amp_ >= 1)
          throw InputError("Oscillator/amplitude: must be below 1 (the contact would open), got " +
                           std::to_string(amp_));
        if (delta0_ * (1 + amp_) >= radius_)
          throw InputError("Oscillator/static overlap: must be small against the radius");
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        if (dealii::Utilities::MPI::n_mpi_processes(ctx.comm) != 1)
          throw InputError("hard_oscillator: runs on one rank (two balls)");
        const auto  &law = std::get<dem::LinearLaw>(dem_.ball_law);
        const double kn = law.kn, ks = law.ks, mu = law.mu;
        const double F0 = kn * delta0_, A = amp_ * delta0_, Ft = tload_ * mu * F0;
        if (Ft > 0 && !(ks > 0))
          throw InputError("Contact/shear stiffness: must be positive with a tangential load");

        dem::Simulation sim(ctx.comm, domain(), dem_.sim, dem_.ball_law, dem_.wall_law);
        add_balls(sim, F0, A, Ft);
        sim.setup();
        const Oscillator o       = start(ctx, sim, kn, A);
        const Records    records = oscillate(ctx, sim, o, kn, A);
        report(ctx, sim, o, records, A, Ft, ks, summary);
      }

    private:
      /// The moving ball and the frequencies of its oscillation.
      struct Oscillator
      {
        std::size_t k = 0;         ///< index of the moving ball in sim.balls()
        double      m = 0, dt = 0; ///< its mass, the time step
        double      omega     = 0; ///< sqrt(k_n/m), the continuous oscillation
        double      theta     = 0; ///< phase per step of the exact discrete solution
        double      omega_num = 0; ///< theta/dt, the central-difference frequency
      };

      /// What the oscillation records.
      struct Records
      {
        double              max_dev = 0, min_overlap = HUGE_VAL, max_slip_ratio = 0;
        double              H0 = std::nan(""), H_dev = 0, H_last = 0;
        double              e_min = HUGE_VAL, e_max = -HUGE_VAL;
        double              sum_u        = 0;
        long                min_contacts = 1 << 30, max_contacts = 0;
        std::vector<double> energy;
        std::vector<double> crossings; ///< upward zero crossings of eta (s)
      };

      dem::Domain
      domain() const
      {
        dem::Domain domain;
        domain.lo = dem::Vec2(-4 * radius_, -2 * radius_);
        domain.hi = dem::Vec2(4 * radius_, 6 * radius_);
        return domain;
      }

      /// Phase 1: the fixed ball and, above it at the overlap delta0 + A, the moving ball
      /// pressed by F0 (and pushed sideways by F_t), rotation fixed.
      void
      add_balls(dem::Simulation &sim, double F0, double A, double Ft) const
      {
        auto fixed   = dem::Simulation::make_ball(0, dem::Vec2::Zero(), radius_, rho_);
        fixed.fixity = dem::dof_all;
        auto ball =
          dem::Simulation::make_ball(1, dem::Vec2(0, 2 * radius_ - delta0_ - A), radius_, rho_);
        ball.fixity = dem::dof_rotation;
        ball.f_ext  = dem::Vec2(Ft, -F0);
        sim.add_ball(fixed);
        sim.add_ball(ball);
      }

      /// Phase 2: the frequencies, and the symmetric leapfrog start of the moving ball.
      Oscillator
      start(const RunContext &ctx, dem::Simulation &sim, double kn, double A) const
      {
        auto             &b = sim.balls();
        Oscillator        o;
        const std::size_t k = o.k = b.id[0] == 1 ? 0 : 1;
        const double      m = o.m = b.mass[k];
        const double      dt = o.dt = sim.time_step();
        const double      omega = o.omega = std::sqrt(kn / m);
        // per step, exact discrete
        const double theta = o.theta = 2 * std::asin(0.5 * omega * dt);
        const double omega_num = o.omega_num = theta / dt;
        // Symmetric leapfrog start: v^{-1/2} = -a_0 dt/2 with a_0 = k_n A/m (upward).
        b.v[k] = dem::Vec2(0, -0.5 * kn * A / m * dt);

        ctx.pcout << "hard_oscillator: dt = " << dt << " s, omega dt = " << omega * dt
                  << ", omega_num/omega - 1 = " << omega_num / omega - 1 << ", " << steps_
                  << " steps (" << steps_ * theta / (2 * M_PI) << " periods)" << std::endl;
        return o;
      }

      /// Phase 3: `Oscillator/steps` steps, one at a time, against the exact discrete
      /// solution; a row of history.csv every `Output/history interval` steps.
      Records
      oscillate(const RunContext &ctx,
                dem::Simulation  &sim,
                const Oscillator &o,
                double            kn,
                double            A) const
      {
        const double      mu = std::get<dem::LinearLaw>(dem_.ball_law).mu;
        const double      m = o.m, dt = o.dt, omega = o.omega, theta = o.theta;
        const std::size_t k = o.k;
        auto             &b = sim.balls();
        Records           r;
        // The loop's accumulators, by their names in the formulas.
        auto &max_dev = r.max_dev, &min_overlap = r.min_overlap;
        auto &max_slip_ratio = r.max_slip_ratio, &sum_u = r.sum_u;
        auto &H0 = r.H0, &H_dev = r.H_dev, &H_last = r.H_last, &e_min = r.e_min, &e_max = r.e_max;
        auto &min_contacts = r.min_contacts, &max_contacts = r.max_contacts;
        auto &energy = r.energy, &crossings = r.crossings;
        CsvWriter history(ctx.output_dir / "history.csv",
                          {"step",
                           "t",
                           "overlap_m",
                           "overlap_discrete_exact_m",
                           "overlap_continuous_m",
                           "energy_J",
                           "shadow_energy_J",
                           "tangential_m",
                           "shear_force_N"},
                          ctx.comm);
        Progress  progress(ctx.comm, dem_.progress_interval_s);

        auto                overlap_of = [&](const dem::Vec2 &x) { return 2 * radius_ - x.norm(); };
        dem::Vec2           x_prev = b.x[k], v_prev = b.v[k];
        double              eta_prev = overlap_of(x_prev) - delta0_;
        const std::uint64_t every    = dem_.history_interval;
        for (std::uint64_t n = 0; n < steps_; ++n)
          {
            // The step's force acts on x_n = x_prev; after it, x = x_{n+1}, v = v_{n+1/2}.
            sim.cycle(1);
            const dem::Vec2 x = b.x[k], v = b.v[k];
            const long      c    = sim.diagnostics().contacts;
            min_contacts         = std::min(min_contacts, c);
            max_contacts         = std::max(max_contacts, c);
            const double delta_n = overlap_of(x_prev), eta = overlap_of(x) - delta0_;
            min_overlap = std::min(min_overlap, delta_n);
            // Exact discrete solution at step n: eta_n = A cos(theta n).
            const double exact_n = A * std::cos(theta * double(n));
            max_dev              = std::max(max_dev, std::abs(delta_n - delta0_ - exact_n));
            const dem::Vec2 vm   = 0.5 * (v_prev + v);
            const double    E =
              0.5 * m * vm.squaredNorm() + 0.5 * kn * (delta_n - delta0_) * (delta_n - delta0_);
            const double H = 0.5 * m * v.y() * v.y() + 0.5 * kn * eta_prev * eta;
            if (std::isnan(H0))
              H0 = H;
            H_dev  = std::max(H_dev, std::abs(H - H0));
            H_last = H;
            e_min  = std::min(e_min, E);
            e_max  = std::max(e_max, E);
            energy.push_back(E);
            if (eta_prev < 0 && eta >= 0)
              crossings.push_back((double(n) + 1 + eta_prev / (eta_prev - eta)) * dt);
            // Contact force on the moving ball at x_n: normal and shear parts.
            const dem::Vec2 F  = b.f[k];
            const dem::Vec2 nn = x_prev / x_prev.norm(), tt(-nn.y(), nn.x());
            const double    fn = F.dot(nn), fs = F.dot(tt);
            if (fn > 0 && mu > 0)
              max_slip_ratio = std::max(max_slip_ratio, std::abs(fs) / (mu * fn));
            sum_u += x_prev.x();
            if ((n + 1) % every == 0 || n + 1 == steps_)
              {
                history.row({double(n),
                             n * dt,
                             delta_n,
                             delta0_ + exact_n,
                             delta0_ + A * std::cos(omega * n * dt),
                             E,
                             H,
                             x_prev.x(),
                             fs});
                progress.update(sim, double(n + 1) / steps_);
              }
            x_prev   = x;
            v_prev   = v;
            eta_prev = eta;
          }
        return r;
      }

      /// Phase 4: frequency, phase, energy and slip against the references, in the summary.
      void
      report(const RunContext      &ctx,
             const dem::Simulation &sim,
             const Oscillator      &o,
             const Records         &r,
             double                 A,
             double                 Ft,
             double                 ks,
             Summary               &summary) const
      {
        const double kn = std::get<dem::LinearLaw>(dem_.ball_law).kn;
        const double dt = o.dt, omega = o.omega, theta = o.theta, omega_num = o.omega_num;
        const double E_osc  = 0.5 * kn * A * A; // the oscillation's energy: the scale
        const auto  &energy = r.energy, &crossings = r.crossings;
        const double max_dev = r.max_dev, min_overlap = r.min_overlap;
        const double H0 = r.H0, H_dev = r.H_dev, H_last = r.H_last, e_min = r.e_min,
                     e_max = r.e_max, sum_u = r.sum_u, max_slip_ratio = r.max_slip_ratio;
        const long min_contacts = r.min_contacts, max_contacts = r.max_contacts;
        // Energy drift: mean over the last tenth of the steps against the first tenth.
        const std::size_t tenth = std::max<std::size_t>(1, energy.size() / 10);
        double            first = 0, last = 0;
        for (std::size_t i = 0; i < tenth; ++i)
          {
            first += energy[i] / tenth;
            last += energy[energy.size() - 1 - i] / tenth;
          }
        double omega_meas = 0;
        if (crossings.size() >= 2)
          omega_meas =
            2 * M_PI * double(crossings.size() - 1) / (crossings.back() - crossings.front());
        const double T_end  = steps_ * dt;
        const double u_mean = sum_u / steps_;
        summary.set("steps", steps_);
        summary.set("time_step_s", dt);
        summary.set("critical_time_step_s", sim.critical_time_step());
        summary.set("omega_dt", omega * dt);
        summary.set("periods", double(steps_) * theta / (2 * M_PI));
        summary.set("omega_analytic", omega);
        summary.set("omega_central_difference", omega_num);
        summary.set("omega_measured", omega_meas);
        summary.set("frequency_shift_predicted", omega_num / omega - 1);
        summary.set("frequency_error_vs_analytic", omega_meas / omega - 1);
        summary.set("frequency_error_vs_central_difference", omega_meas / omega_num - 1);
        // Phase lead over the continuous oscillation at the end of the run (rad; omega_num >
        // omega: central differences run fast), and the
        // largest deviation from the exact discrete solution as a phase (rad, = dev/A).
        summary.set("phase_lead_vs_analytic_end_rad", (omega_num - omega) * T_end);
        summary.set("phase_error_vs_discrete_max_rad", max_dev / A);
        summary.set("energy_oscillation_J", E_osc);
        summary.set("energy_drift_relative", (last - first) / E_osc);
        summary.set("energy_fluctuation_relative", (e_max - e_min) / E_osc);
        summary.set("energy_fluctuation_predicted", omega * dt * omega * dt / 4);
        summary.set("shadow_energy_drift_relative", (H_last - H0) / E_osc);
        summary.set("shadow_energy_max_deviation_relative", H_dev / E_osc);
        summary.set("min_overlap_m", min_overlap);
        summary.set("min_overlap_over_static", min_overlap / delta0_);
        summary.set("contacts_min", min_contacts);
        summary.set("contacts_max", max_contacts);
        summary.set("list_builds", static_cast<long>(sim.rebuilds()));
        summary.set("tangential_force_N", Ft);
        summary.set("max_shear_over_friction_limit", max_slip_ratio);
        summary.set("tangential_mean_m", u_mean);
        summary.set("tangential_mean_expected_m", ks > 0 ? Ft / ks : 0.0);
        summary.set("tangential_mean_relative_error",
                    Ft > 0 ? std::abs(u_mean / (Ft / ks) - 1) : 0.0);
        ctx.pcout << "hard_oscillator: omega measured/numerical - 1 = "
                  << omega_meas / omega_num - 1
                  << ", measured/analytic - 1 = " << omega_meas / omega - 1
                  << "; max deviation from the discrete solution " << max_dev / A
                  << " A; energy drift " << (last - first) / E_osc << ", fluctuation "
                  << (e_max - e_min) / E_osc << " (predicted " << omega * dt * omega * dt / 4
                  << "), shadow drift " << (H_last - H0) / E_osc
                  << " of the oscillation energy; min overlap " << min_overlap / delta0_
                  << " delta0" << std::endl;
      }

    private:
      DemConfig     dem_;
      double        radius_ = 0, rho_ = 0, delta0_ = 0, amp_ = 0, tload_ = 0;
      std::uint64_t steps_ = 0;
    };
  } // namespace

  namespace
  {
    const SceneRegistration
      registration("hard_oscillator",
                   "ball pressed on a fixed ball: 10^7-step undamped oscillation",
                   make_scene<HardOscillatorScene>);
  } // namespace
} // namespace cairn
