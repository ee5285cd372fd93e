// The lattice benchmark and energy-conservation scene (REFERENCE.md 3.3).
// Defined so that another code can run exactly the same scene: a periodic box holding a
// hexagonal lattice of discs of radius 0.2 m at spacing 0.399 m (each disc overlaps its six
// neighbours by 1 mm), positions perturbed uniformly by up to +-0.0003 m in x and y,
// density 2700 kg/m^3, k_n = 4e10 N/m, k_s = 2e10 N/m, mu = 0.5, no damping, no gravity,
// dt = 2e-6 s.
#include <cmath>

#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "common.h"
#include "dem/error.h"

namespace cairn
{
  namespace
  {
    class LatticeScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        DemDefaults d;
        d.normal_stiffness = 4e10;
        d.shear_stiffness  = 2e10;
        d.friction         = 0.5;
        d.local_damping    = 0.0;
        d.time_step        = 2e-6;
        declare_dem_parameters(prm, d);
        prm.enter_subsection("Lattice");
        prm.declare_entry("balls",
                          "10000",
                          dealii::Patterns::Integer(1),
                          "Target number of balls; the lattice is the nearest nx x ny "
                          "(ny even, box about square).");
        prm.declare_entry("steps", "1000", dealii::Patterns::Integer(0), "Steps to run.");
        prm.declare_entry("radius", "0.2", dealii::Patterns::Double(), "Ball radius (m).");
        prm.declare_entry("spacing",
                          "0.399",
                          dealii::Patterns::Double(),
                          "Distance between lattice neighbours (m).");
        prm.declare_entry("perturbation",
                          "0.0003",
                          dealii::Patterns::Double(),
                          "Uniform random perturbation of x and y, +- this (m).");
        prm.declare_entry("initial speed",
                          "0",
                          dealii::Patterns::Double(),
                          "Uniform random initial velocity components, +- this (m/s).");
        prm.declare_entry("density", "2700", dealii::Patterns::Double(), "kg/m^3");
        prm.declare_entry("seed", "1", dealii::Patterns::Integer(0), "Random seed.");
        prm.declare_entry("bonded",
                          "false",
                          dealii::Patterns::Bool(),
                          "Every initially touching pair (the 3 neighbour pairs per disc) gets "
                          "an unbreakable parallel bond (lambda = 1) whose normal and shear "
                          "stiffness equal the contact's: Ebar_c = k_n (kbar_n A = Ebar_c / 2R "
                          "x 2R), kbar_n/kbar_s = k_n/k_s.");
        prm.declare_entry("bond model",
                          "parallel",
                          dealii::Patterns::Selection("parallel|flat joint"),
                          "The bonds of Lattice/bonded: parallel bonds beside the contacts, or "
                          "flat joints (REFERENCE.md 7.2) of the same pair stiffness (E* = k_n, "
                          "k* = k_n/k_s, lambda = 1, unbreakable elements), which replace the "
                          "contacts of their pairs.");
        prm.declare_entry("flat joint elements",
                          "2",
                          dealii::Patterns::Integer(),
                          "Elements of a flat joint (Lattice/bond model = flat joint).");
        prm.declare_entry("track energy",
                          "false",
                          dealii::Patterns::Bool(),
                          "Record kinetic and strain energy every history interval and "
                          "report the drift.");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        prm.enter_subsection("Lattice");
        balls_        = prm.get_integer("balls");
        steps_        = prm.get_integer("steps");
        radius_       = prm.get_double("radius");
        spacing_      = prm.get_double("spacing");
        perturbation_ = prm.get_double("perturbation");
        speed_        = prm.get_double("initial speed");
        density_      = prm.get_double("density");
        seed_         = prm.get_integer("seed");
        energy_       = prm.get_bool("track energy");
        bonded_       = prm.get_bool("bonded");
        flat_joint_   = prm.get("bond model") == "flat joint";
        elements_     = prm.get_integer("flat joint elements");
        prm.leave_subsection();
        require_positive("Lattice/radius", radius_);
        require_positive("Lattice/spacing", spacing_);
        require_positive("Lattice/density", density_);
        require_non_negative("Lattice/perturbation", perturbation_);
        require_non_negative("Lattice/initial speed", speed_);
        if (elements_ < 1 || elements_ > dem::FlatJointLaw::max_elements)
          throw InputError("Lattice/flat joint elements: must be between 1 and " +
                           std::to_string(dem::FlatJointLaw::max_elements) + ", got " +
                           std::to_string(elements_));
        dem_.sim.track_energy = energy_;
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        const double baseline = current_memory_bytes(ctx.comm);
        const double h        = spacing_ * std::sqrt(3.0) / 2;
        long         nx       = std::max(3L, std::lround(std::sqrt(balls_ * std::sqrt(3.0) / 2)));
        long         ny       = std::max(4L, 2 * std::lround(0.5 * balls_ / nx));
        dem::Domain  domain;
        domain.lo       = dem::Vec2::Zero();
        domain.hi       = dem::Vec2(nx * spacing_, ny * h);
        domain.periodic = {{true, true}};
        dem::Simulation sim(ctx.comm, domain, dem_.sim, dem_.ball_law, dem_.wall_law);
        add_balls(sim, nx, ny);
        const auto t_setup = std::chrono::steady_clock::now();
        sim.setup();
        const double setup_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();
        const long n       = sim.total_balls();
        const long n_bonds = bonded_ ? install_bonds(sim) : 0;
        ctx.pcout << "lattice: " << n << " balls (" << nx << " x " << ny
                  << "), dt = " << sim.time_step() << " s (critical " << sim.critical_time_step()
                  << " s), " << steps_ << " steps" << std::endl;

        Energy       energy;
        const double loop_s = cycle(ctx, sim, energy);
        report(ctx, sim, energy, {n, n_bonds, loop_s, setup_s, baseline}, summary);
        BallVtkSeries vtk(ctx.output_dir, ctx.comm);
        if (n <= 200000)
          vtk.write(sim);
      }

    private:
      /// The total energy at each record.
      struct Energy
      {
        std::vector<double> steps, total;
      };

      /// The counts and times report() reads.
      struct Counts
      {
        long   n = 0, n_bonds = 0;
        double loop_s = 0, setup_s = 0, baseline = 0; ///< wall seconds; bytes per rank
      };

      /// Phase 1: the hexagonal lattice of nx x ny balls, perturbed, with random velocities.
      void
      add_balls(dem::Simulation &sim, long nx, long ny) const
      {
        const double h = spacing_ * std::sqrt(3.0) / 2;
        Random       rng(seed_);
        for (long r = 0; r < ny; ++r)
          for (long c = 0; c < nx; ++c)
            {
              const dem::Vec2 p((c + 0.25 + 0.5 * (r % 2)) * spacing_, (r + 0.5) * h);
              const dem::Vec2 dp(rng.uniform(-perturbation_, perturbation_),
                                 rng.uniform(-perturbation_, perturbation_));
              auto            b = dem::Simulation::make_ball(r * nx + c, p + dp, radius_, density_);
              b.v = dem::Vec2(rng.uniform(-speed_, speed_), rng.uniform(-speed_, speed_));
              sim.add_ball(b);
            }
      }

      /// Phase 2 (Lattice/bonded): unbreakable bonds of the contacts' stiffness between the
      /// touching balls; returns their number.
      long
      install_bonds(dem::Simulation &sim) const
      {
        dem::ParallelBondLaw law;
        std::visit(
          [&](const auto &l) {
            law.modulus         = l.normal_stiffness();
            law.stiffness_ratio = l.normal_stiffness() / l.shear_stiffness();
          },
          dem_.ball_law);
        if (!(law.stiffness_ratio > 0 && std::isfinite(law.stiffness_ratio)))
          throw InputError("Lattice/bonded: needs positive normal and shear stiffness");
        dem::BondStrengths unbreakable;
        unbreakable.tensile_mean = unbreakable.shear_mean = 1e300;
        if (flat_joint_)
          {
            // The interface's pair stiffness k_n 2 Rbar = E* / 2R x 2R = E*.
            dem::FlatJointLaw joint;
            joint.modulus         = law.modulus;
            joint.stiffness_ratio = law.stiffness_ratio;
            joint.elements        = elements_;
            return sim.install_bonds(joint, unbreakable, 0.0);
          }
        return sim.install_bonds(law, unbreakable, 0.0);
      }

      /// Phase 3: Lattice/steps steps, a row of history.csv every `Output/history interval`;
      /// returns the wall seconds of the loop.
      double
      cycle(const RunContext &ctx, dem::Simulation &sim, Energy &energy) const
      {
        auto     &steps = energy.steps, &total = energy.total;
        CsvWriter history(
          ctx.output_dir / "history.csv",
          {"step", "t", "kinetic_J", "strain_J", "total_J", "contacts", "unbalanced_ratio"},
          ctx.comm);
        Progress progress(ctx.comm, dem_.progress_interval_s);
        auto     record = [&] {
          const auto  &d = sim.diagnostics();
          const double E = d.kinetic_energy + d.strain_energy;
          history.row({double(d.step),
                       d.time,
                       d.kinetic_energy,
                       d.strain_energy,
                       E,
                       double(d.contacts),
                       d.unbalanced_ratio});
          steps.push_back(d.step);
          total.push_back(E);
        };
        const auto          t0    = std::chrono::steady_clock::now();
        std::uint64_t       done  = 0;
        const std::uint64_t chunk = dem_.history_interval;
        while (done < steps_)
          {
            const std::uint64_t k = std::min<std::uint64_t>(chunk, steps_ - done);
            sim.cycle(k);
            done += k;
            record();
            progress.update(sim, double(done) / steps_);
          }
        const double loop_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return loop_s;
      }

      /// Phase 4: the throughput, memory and energy drift in the summary; the energy plot.
      void
      report(const RunContext      &ctx,
             const dem::Simulation &sim,
             const Energy          &energy,
             const Counts          &counts,
             Summary               &summary) const
      {
        const auto  &steps = energy.steps, &total = energy.total;
        const long   n = counts.n, n_bonds = counts.n_bonds;
        const double loop_s = counts.loop_s, setup_s = counts.setup_s, baseline = counts.baseline;
        const double rate      = loop_s > 0 ? double(n) * steps_ / loop_s : 0;
        const double bond_rate = loop_s > 0 ? double(n_bonds) * steps_ / loop_s : 0;
        const double mem       = peak_memory_bytes(ctx.comm) - baseline;
        const int    ranks     = sim.decomposition().n_ranks();
        ctx.pcout << "lattice: " << rate << " ball-steps/s (" << rate / ranks << " per rank), "
                  << sim.diagnostics().contacts << " contacts, " << sim.rebuilds()
                  << " list builds, " << n_bonds << " bonds (" << bond_rate
                  << " bond updates/s), peak memory " << mem / n * ranks
                  << " B/ball (summed over ranks, above the "
                     "memory before the scene was built)"
                  << std::endl;

        summary.set("balls", n);
        summary.set("steps", steps_);
        summary.set("loop_wall_s", loop_s);
        summary.set("setup_wall_s", setup_s);
        summary.set("particle_steps_per_s", rate);
        summary.set("particle_steps_per_s_per_rank", rate / ranks);
        summary.set("contacts", sim.diagnostics().contacts);
        summary.set("bonded", bonded_);
        summary.set("bonds", n_bonds);
        summary.set("bond_model", bonded_ ? sim.bond_model_name() : std::string("none"));
        summary.set("bonds_intact", sim.diagnostics().bonds);
        summary.set("bond_updates_per_s", bond_rate);
        summary.set("list_builds", static_cast<long>(sim.rebuilds()));
        summary.set("time_step_s", sim.time_step());
        summary.set("critical_time_step_s", sim.critical_time_step());
        summary.set("peak_memory_bytes_per_rank", mem + baseline);
        summary.set("baseline_memory_bytes_per_rank", baseline);
        summary.set("bytes_per_ball", mem * ranks / n);
        summary.set("contact_model", dem::model_name(dem_.ball_law));
        if (!total.empty())
          {
            // Drift: mean energy over the last tenth of the records against the first tenth;
            // the leapfrog energy oscillates by O((omega dt)^2) around a constant (no drift).
            const std::size_t m     = std::max<std::size_t>(1, total.size() / 10);
            double            first = 0, last = 0, emax = total[0], emin = total[0];
            for (std::size_t i = 0; i < m; ++i)
              {
                first += total[i] / m;
                last += total[total.size() - 1 - i] / m;
              }
            for (const double e : total)
              emax = std::max(emax, e), emin = std::min(emin, e);
            summary.set("energy_initial_J", total.front());
            summary.set("energy_final_J", total.back());
            summary.set("energy_drift_relative", (last - first) / std::abs(first));
            summary.set("energy_fluctuation_relative", (emax - emin) / std::abs(first));
            if (energy_)
              write_svg_plot(ctx.output_dir / "energy.svg",
                             {"Lattice: kinetic + strain energy (undamped)", "step", "energy (J)"},
                             {{"total energy", steps, total}});
          }
      }

      DemConfig     dem_;
      long          balls_  = 0;
      std::uint64_t steps_  = 0;
      double        radius_ = 0, spacing_ = 0, perturbation_ = 0, speed_ = 0, density_ = 0;
      std::uint64_t seed_   = 1;
      bool          energy_ = false, bonded_ = false, flat_joint_ = false;
      long          elements_ = 2;
    };
  } // namespace

  namespace
  {
    const SceneRegistration
      registration("lattice",
                   "periodic hexagonal lattice: throughput benchmark and energy conservation",
                   make_scene<LatticeScene>);
  } // namespace
} // namespace cairn
