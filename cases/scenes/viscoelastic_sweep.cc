// Error against cost of the generalized Kelvin contact. For each dt/tau and
// both integrators: the relaxation of one fresh contact under a held overlap u0 and a held
// shear displacement u_s0 (imposed in the first step), max relative error over [0, 5 tau]
// against the closed form (REFERENCE.md 2.2)
//   f(t) = u0 [K_m K_k/(K_m+K_k) + K_m^2/(K_m+K_k) exp(-t/tau)],  tau = C_k/(K_m+K_k),
// and the cost of one contact update (normal + shear chain, KelvinLaw::compute) measured on a
// batch of many independent contact states, against LinearLaw::compute on the same batch.
// No Simulation is built: this measures the law alone (the lattice benchmark measures it in
// the force loop).
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "common.h"
#include "dem/contact/linear.h"
#include "dem/contact/viscoelastic.h"
#include "dem/error.h"

namespace cairn
{
  namespace
  {
    using dem::ViscoelasticIntegrator;

    class ViscoelasticSweepScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        prm.enter_subsection("Sweep");
        prm.declare_entry("K_m",
                          "1e7",
                          dealii::Patterns::Double(),
                          "Series spring K_m (N/m), normal and shear (seed: 1e7).");
        prm.declare_entry("K_k",
                          "1e7",
                          dealii::Patterns::Double(),
                          "Kelvin spring K_k (N/m), normal and shear (seed: 1e7).");
        prm.declare_entry("C_k",
                          "1e7",
                          dealii::Patterns::Double(),
                          "Kelvin dashpot C_k (N s/m), normal and shear (seed: 1e7).");
        prm.declare_entry("overlap",
                          "0.05",
                          dealii::Patterns::Double(),
                          "Overlap u0 held from t = 0 (m).");
        prm.declare_entry("shear displacement",
                          "0.01",
                          dealii::Patterns::Double(),
                          "Shear displacement imposed in the first step and held (m); keep "
                          "K_m u_s0 below friction x the relaxed normal force (no slip).");
        prm.declare_entry("friction", "0.5", dealii::Patterns::Double(), "Coulomb mu.");
        prm.declare_entry("dt over tau",
                          "1e-3, 1e-2, 1e-1, 1, 10, 100",
                          dealii::Patterns::List(dealii::Patterns::Double()),
                          "Time steps of the sweep, as multiples of tau.");
        prm.declare_entry("duration over tau",
                          "5",
                          dealii::Patterns::Double(),
                          "Relaxation run length in tau (at least 3 steps are run).");
        prm.declare_entry("order fit below",
                          "0.15",
                          dealii::Patterns::Double(),
                          "The trapezoidal order is the least-squares slope of log(error) "
                          "against log(dt/tau) over the points with dt/tau below this.");
        prm.declare_entry("timing states",
                          "100000",
                          dealii::Patterns::Integer(1),
                          "Independent contact states in the timing batch.");
        prm.declare_entry("timing seconds",
                          "0.2",
                          dealii::Patterns::Double(),
                          "Minimum wall time of each timing (s); 0 skips the timings.");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        prm.enter_subsection("Sweep");
        km_     = prm.get_double("K_m");
        kk_     = prm.get_double("K_k");
        ck_     = prm.get_double("C_k");
        u0_     = prm.get_double("overlap");
        us0_    = prm.get_double("shear displacement");
        mu_     = prm.get_double("friction");
        ratios_ = dealii::Utilities::string_to_double(
          dealii::Utilities::split_string_list(prm.get("dt over tau")));
        periods_   = prm.get_double("duration over tau");
        fit_below_ = prm.get_double("order fit below");
        states_    = prm.get_integer("timing states");
        seconds_   = prm.get_double("timing seconds");
        prm.leave_subsection();
        require_positive("Sweep/K_m", km_);
        require_positive("Sweep/K_k", kk_);
        require_positive("Sweep/C_k", ck_);
        require_positive("Sweep/overlap", u0_);
        require_non_negative("Sweep/shear displacement", us0_);
        require_non_negative("Sweep/friction", mu_);
        require_positive("Sweep/duration over tau", periods_);
        require_non_negative("Sweep/timing seconds", seconds_);
        if (ratios_.empty())
          throw InputError("Sweep/dt over tau: needs at least one value");
        for (const double r : ratios_)
          require_positive("Sweep/dt over tau", r);
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        const double tau      = ck_ / (km_ + kk_);
        double       checksum = 0;
        const auto   rows     = sweep(ctx, tau, checksum);
        const Order  order    = trapezoidal_order(rows);
        const Table  table    = write_table(ctx, rows);
        write_plot(ctx, table);
        report(ctx, summary, tau, order, rows, table, checksum);
      }

    private:
      /// One dt/tau of the sweep: the error of each integrator (trapezoidal, exponential) and
      /// the cost of an update, with the linear law's for comparison.
      struct Row
      {
        double ratio, dt;
        long   steps;
        double err[2], ns[2], ns_linear;
      };

      /// The relaxation error and the timings at every dt/tau; the timings' forces are summed
      /// into `checksum`.
      std::vector<Row>
      sweep(const RunContext &ctx, double tau, double &checksum) const
      {
        const dem::KelvinParameters  p{km_, kk_, ck_};
        std::vector<Row>             rows;
        const ViscoelasticIntegrator integ[2] = {ViscoelasticIntegrator::trapezoidal,
                                                 ViscoelasticIntegrator::exponential};
        for (const double ratio : ratios_)
          {
            Row row{};
            row.ratio = ratio;
            row.dt    = ratio * tau;
            row.steps = std::max(3L, static_cast<long>(std::ceil(periods_ / ratio - 1e-9)));
            for (int k = 0; k < 2; ++k)
              {
                const dem::KelvinLaw law(p, p, mu_, integ[k], row.dt);
                row.err[k] = relaxation_error(law, row.dt, row.steps);
                row.ns[k]  = seconds_ > 0 ? ns_per_update(law, row.dt, checksum) : 0;
              }
            dem::LinearLaw linear;
            linear.kn     = km_;
            linear.ks     = km_;
            linear.mu     = mu_;
            row.ns_linear = seconds_ > 0 ? ns_per_update(linear, row.dt, checksum) : 0;
            rows.push_back(row);
            ctx.pcout << "viscoelastic_sweep: dt/tau = " << ratio << ": error trapezoidal "
                      << row.err[0] << ", exponential " << row.err[1] << "; ns/update " << row.ns[0]
                      << ", " << row.ns[1] << ", linear " << row.ns_linear << std::endl;
          }
        return rows;
      }

      /// The trapezoidal order and the number of points it is fitted to.
      struct Order
      {
        double order;
        int    points;
      };
      /// Least-squares slope of log(error) against log(dt/tau) over the small steps, where the
      /// trapezoidal error is in its asymptotic range, e ~ (dt/tau)^2/12.
      Order
      trapezoidal_order(const std::vector<Row> &rows) const
      {
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        int    n = 0;
        for (const auto &r : rows)
          if (r.ratio < fit_below_ && r.err[0] > 0)
            {
              const double x = std::log(r.ratio), y = std::log(r.err[0]);
              sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
            }
        return {n >= 2 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : std::nan(""), n};
      }

      /// The columns of the plot, the largest errors and the best timings.
      struct Table
      {
        std::vector<double> x, et, ee; ///< dt/tau, trapezoidal and exponential errors
        double              exp_max = 0, trap_max = 0;
        double              best[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}; ///< ns: trap., exp., linear
      };
      /// sweep.csv, one line per dt/tau.
      Table
      write_table(const RunContext &ctx, const std::vector<Row> &rows) const
      {
        CsvWriter csv(ctx.output_dir / "sweep.csv",
                      {"dt_over_tau",
                       "dt_s",
                       "steps",
                       "error_trapezoidal",
                       "error_exponential",
                       "ns_per_update_trapezoidal",
                       "ns_per_update_exponential",
                       "ns_per_update_linear"},
                      ctx.comm);
        Table     t;
        // Timings: the best over the rows (the machine may be shared; the cost of an update
        // does not depend on dt, the coefficients are precomputed).
        for (const auto &r : rows)
          {
            csv.row(
              {r.ratio, r.dt, double(r.steps), r.err[0], r.err[1], r.ns[0], r.ns[1], r.ns_linear});
            t.x.push_back(r.ratio);
            t.et.push_back(r.err[0]);
            // An error of exactly 0 (possible for the exact update) is drawn at 1e-17.
            t.ee.push_back(std::max(r.err[1], 1e-17));
            t.exp_max  = std::max(t.exp_max, r.err[1]);
            t.trap_max = std::max(t.trap_max, r.err[0]);
            t.best[0]  = std::min(t.best[0], r.ns[0]);
            t.best[1]  = std::min(t.best[1], r.ns[1]);
            t.best[2]  = std::min(t.best[2], r.ns_linear);
          }
        return t;
      }

      /// sweep.svg: both errors against dt/tau with the trapezoidal rule's leading term.
      void
      write_plot(const RunContext &ctx, const Table &t) const
      {
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) != 0)
          return;
        std::vector<double> ref;
        for (const double r : t.x)
          ref.push_back(r * r / 12 * km_ / (km_ + kk_));
        write_svg_plot(ctx.output_dir / "sweep.svg",
                       {"Kelvin relaxation: max relative error over 5 tau",
                        "dt / tau",
                        "max relative error",
                        true,
                        true},
                       {{"trapezoidal (REFERENCE 2.1)", t.x, t.et, true},
                        {"exponential (REFERENCE 2.3)", t.x, t.ee, true},
                        {"(dt/tau)^2/12 K_m/(K_m+K_k)", t.x, ref, false, true}});
      }

      void
      report(const RunContext       &ctx,
             Summary                &summary,
             double                  tau,
             const Order            &order,
             const std::vector<Row> &rows,
             const Table            &t,
             double                  checksum) const
      {
        summary.set("tau_s", tau);
        summary.set("trapezoidal_order", order.order);
        summary.set("trapezoidal_order_points", order.points);
        summary.set("trapezoidal_max_error", t.trap_max);
        summary.set("exponential_max_error", t.exp_max);
        summary.set("dt_over_tau", t.x);
        summary.set("error_trapezoidal", t.et);
        std::vector<double> eraw;
        for (const auto &r : rows)
          eraw.push_back(r.err[1]);
        summary.set("error_exponential", eraw);
        if (seconds_ > 0)
          {
            summary.set("ns_per_update_trapezoidal", t.best[0]);
            summary.set("ns_per_update_exponential", t.best[1]);
            summary.set("ns_per_update_linear", t.best[2]);
            summary.set("timing_states", states_);
            summary.set("timing_checksum", checksum);
          }
        ctx.pcout << "viscoelastic_sweep: trapezoidal order " << order.order
                  << ", exponential max error " << t.exp_max << std::endl;
      }

      /// Closed form of REFERENCE.md 2.2 (the same for the shear chain, its own u0).
      double
      relaxation(double u0, double t) const
      {
        return u0 * (km_ * kk_ / (km_ + kk_) +
                     km_ * km_ / (km_ + kk_) * std::exp(-t * (km_ + kk_) / ck_));
      }

      /// Max relative error of f_n and f_s over steps 0..steps of a fresh held contact.
      double
      relaxation_error(const dem::KelvinLaw &law, double dt, long steps) const
      {
        dem::KelvinLaw::State s;
        double                err = 0;
        for (long i = 0; i <= steps; ++i)
          {
            const double t = i * dt;
            const auto   f = law.compute({u0_, 0.0, i == 0 ? us0_ : 0.0, dt}, s);
            err = std::max(err, std::abs(f.fn - relaxation(u0_, t)) / relaxation(u0_, t));
            if (us0_ > 0) // f_s on b opposes the displacement
              err = std::max(err, std::abs(-f.fs - relaxation(us0_, t)) / relaxation(us0_, t));
          }
        return err;
      }

      /**
       * ns per Law::compute over a batch of independent states: each state has its own
       * overlap (0.5 to 1.5 u0) and a shear increment that changes sign every step (the
       * contacts stay mostly below the Coulomb cap, as in a lattice). The forces are summed
       * into `checksum`, which goes into summary.json, so the work cannot be optimised away.
       */
      template <typename Law>
      double
      ns_per_update(const Law &law, double dt, double &checksum) const
      {
        Random                              rng(12345);
        std::vector<dem::ContactKinematics> kin(states_);
        for (auto &k : kin)
          k = {u0_ * rng.uniform(0.5, 1.5), 0.0, 1e-3 * u0_ * rng.uniform(-1, 1), dt};
        std::vector<typename Law::State> st(states_);
        double                           sum   = 0;
        auto                             sweep = [&](double sign) {
          for (std::size_t i = 0; i < kin.size(); ++i)
            {
              dem::ContactKinematics k = kin[i];
              k.shear_increment *= sign;
              const dem::ContactForce f = law.compute(k, st[i]);
              sum += f.fn + f.fs;
            }
        };
        sweep(1.0); // first contact of every state, not timed
        long       passes = 0;
        const auto t0     = std::chrono::steady_clock::now();
        double     wall   = 0;
        do
          {
            for (int r = 0; r < 10; ++r, ++passes)
              sweep(passes % 2 ? 1.0 : -1.0);
            wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          }
        while (wall < seconds_);
        checksum += sum;
        return 1e9 * wall / (double(passes) * states_);
      }

      double              km_ = 0, kk_ = 0, ck_ = 0, u0_ = 0, us0_ = 0, mu_ = 0;
      std::vector<double> ratios_;
      double              periods_ = 5, fit_below_ = 0.15, seconds_ = 0.2;
      long                states_ = 100000;
    };
  } // namespace

  namespace
  {
    const SceneRegistration registration("viscoelastic_sweep",
                                         "Kelvin contact: error and ns/update against dt/tau",
                                         make_scene<ViscoelasticSweepScene>);
  } // namespace
} // namespace cairn
