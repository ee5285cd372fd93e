// Two hard cases on a bonded hexagonal block between platens.
//
// hard_stiffness_contrast: a block periodic in x, its lower rows equal balls touching
// on a hexagonal lattice and joined by parallel bonds (kbar_n A = Ebar for equal balls, so
// Ebar = 1e11 Pa gives 1e11 N/m normal and, with kbar_n/kbar_s = 10, 1e10 N/m shear), its
// upper rows the same lattice of slightly smaller, unbonded balls (linear contacts of
// 1e8 N/m), between a fixed floor and a top platen moving down, both 100 times stiffer than
// the ball contacts. Shows:
//  - the automatic step adapts: the engine's critical step equals PFC's estimate rebuilt here
//    by brute force from every ball's potential contacts, bonds and walls, and falls by the
//    square root of the stiffness contrast when the bonds are installed;
//  - the result does not depend on the step: the same scene at a 10 times smaller step gives
//    the same platen forces and ball positions (quasi-static loading, local damping).
//
// hard_avalanche: a fully bonded block, free at its sides, compressed by two platens
// past its peak: the brittle lattice fails in an avalanche of bond breaks within a few steps.
// Energy balance with SimulationParameters::track_energy, every record in energy.csv:
//   work of the platens = strain energy (contacts + bonds) + kinetic + local damping
//                         + Coulomb slip + viscous dashpots + energy of the broken bonds.
#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "common.h"
#include "dem/error.h"

namespace cairn
{
  namespace
  {
    using dem::Vec2;

    /// Geometry of a block of `rows` x `columns` balls on a hexagonal lattice of spacing 2R.
    struct Block
    {
      long          columns = 10, rows = 12, bonded_rows = 6;
      double        radius = 0.01, density = 2650, shrink = 1e-3, spread = 0;
      bool          periodic = true;
      std::uint64_t seed     = 1;

      double
      spacing() const
      {
        return 2 * radius;
      }
      double
      row_height() const
      {
        return spacing() * std::sqrt(3.0) / 2;
      }
      double
      width() const
      {
        return columns * spacing();
      }
      /// y of the top of the highest ball.
      double
      top() const
      {
        return (rows - 1) * row_height() + radius;
      }

      /// Balls: bonded rows of radius R, upper rows R (1 - shrink - spread u), u in [0, 1).
      std::vector<dem::Balls::Record>
      balls() const
      {
        std::vector<dem::Balls::Record> out;
        Random                          rng(seed);
        for (long r = 0; r < rows; ++r)
          for (long c = 0; c < columns; ++c)
            {
              double R = radius;
              if (r >= bonded_rows)
                R = radius * (1 - shrink - spread * rng.uniform(0, 1));
              const Vec2 x((c + 0.25 + 0.5 * (r % 2)) * spacing(), r * row_height());
              out.push_back(dem::Simulation::make_ball(r * columns + c, x, R, density));
            }
        return out;
      }
    };

    void
    declare_block(dealii::ParameterHandler &prm, const Block &b)
    {
      prm.enter_subsection("Block");
      prm.declare_entry("columns", std::to_string(b.columns), dealii::Patterns::Integer(2), "");
      prm.declare_entry("rows", std::to_string(b.rows), dealii::Patterns::Integer(2), "");
      prm.declare_entry("bonded rows",
                        std::to_string(b.bonded_rows),
                        dealii::Patterns::Integer(0),
                        "The lowest rows, bonded; the rows above are unbonded.");
      prm.declare_entry("radius", format_default(b.radius), dealii::Patterns::Double(), "m");
      prm.declare_entry("density", format_default(b.density), dealii::Patterns::Double(), "kg/m^3");
      prm.declare_entry("shrink",
                        format_default(b.shrink),
                        dealii::Patterns::Double(),
                        "Unbonded balls are smaller by this fraction (a gap, so no bond forms).");
      prm.declare_entry("radius spread",
                        format_default(b.spread),
                        dealii::Patterns::Double(),
                        "... and by up to this fraction more, at random.");
      prm.declare_entry("seed", std::to_string(b.seed), dealii::Patterns::Integer(0), "");
      prm.leave_subsection();
    }

    Block
    parse_block(dealii::ParameterHandler &prm, bool periodic)
    {
      Block b;
      prm.enter_subsection("Block");
      b.columns     = prm.get_integer("columns");
      b.rows        = prm.get_integer("rows");
      b.bonded_rows = prm.get_integer("bonded rows");
      b.radius      = prm.get_double("radius");
      b.density     = prm.get_double("density");
      b.shrink      = prm.get_double("shrink");
      b.spread      = prm.get_double("radius spread");
      b.seed        = prm.get_integer("seed");
      prm.leave_subsection();
      b.periodic = periodic;
      require_positive("Block/radius", b.radius);
      require_positive("Block/density", b.density);
      if (b.bonded_rows > b.rows)
        throw InputError("Block/bonded rows: must not exceed Block/rows");
      if (!(b.shrink > 0 && b.shrink + b.spread < 0.5) || b.spread < 0)
        throw InputError("Block/shrink: must be positive, with the radius spread below 0.5");
      if (periodic && b.columns % 2)
        throw InputError("Block/columns: must be even (periodic lattice)");
      return b;
    }

    /// The Bonds entries of a block: one strength for tension and shear.
    BondDefaults
    block_bonds(const char *modulus, const char *ratio, const char *strength, const char *std)
    {
      BondDefaults d;
      d.entries         = BondDefaults::Entries::one_strength;
      d.flat_joint      = false;
      d.modulus         = modulus;
      d.stiffness_ratio = ratio;
      d.strength_mean   = strength;
      d.strength_std    = std;
      return d;
    }

    /// The platens: a floor at the block's bottom and a top wall at its top (both longer than
    /// the block), with the given velocities.
    void
    add_platens(dem::Simulation &sim, const Block &b, double vb, double vt)
    {
      const double w = b.width(), R = b.radius;
      dem::Wall    floor, top;
      floor.p0       = Vec2(-w, -R);
      floor.p1       = Vec2(2 * w, -R);
      top.p0         = Vec2(2 * w, b.top());
      top.p1         = Vec2(-w, b.top());
      floor.velocity = Vec2(0, vb);
      top.velocity   = Vec2(0, -vt);
      sim.add_wall(floor);
      sim.add_wall(top);
    }

    dem::Domain
    block_domain(const Block &b)
    {
      dem::Domain d;
      if (b.periodic)
        {
          d.lo       = Vec2(0, -3 * b.radius);
          d.hi       = Vec2(b.width(), b.top() + 2 * b.radius);
          d.periodic = {{true, false}};
        }
      else
        {
          const double m = 0.5 * std::max(b.width(), b.top());
          d.lo           = Vec2(-m, -m);
          d.hi           = Vec2(b.width() + m, b.top() + m);
        }
      return d;
    }

    // ------------------------------------------------------------ hard_stiffness_contrast
    class StiffnessContrastScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        DemDefaults d;
        d.normal_stiffness = 1e8;
        d.shear_stiffness  = 1e8;
        d.friction         = 0.5;
        d.local_damping    = 0.7;
        declare_dem_parameters(prm, d);
        declare_block(prm, Block());
        bonds_block().declare(prm);
        prm.enter_subsection("Loading");
        prm.declare_entry("platen speed",
                          "0.02",
                          dealii::Patterns::Double(),
                          "Top platen speed, downward (m/s).");
        prm.declare_entry("platen displacement",
                          "1e-4",
                          dealii::Patterns::Double(),
                          "Total displacement of the top platen (m).");
        prm.declare_entry("records",
                          "5",
                          dealii::Patterns::Integer(1),
                          "Equally spaced times at which the two runs are compared.");
        prm.declare_entry("step ratio",
                          "10",
                          dealii::Patterns::Double(),
                          "The reference run uses the automatic step divided by this.");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        if (!std::holds_alternative<dem::LinearLaw>(dem_.ball_law))
          throw InputError("Contact/model: this scene uses the linear law");
        block_ = parse_block(prm, true);
        bonds_block().parse(prm);
        prm.enter_subsection("Loading");
        speed_   = prm.get_double("platen speed");
        disp_    = prm.get_double("platen displacement");
        records_ = prm.get_integer("records");
        ratio_   = prm.get_double("step ratio");
        prm.leave_subsection();
        require_positive("Loading/platen speed", speed_);
        require_positive("Loading/platen displacement", disp_);
        if (!(ratio_ >= 1))
          throw InputError("Loading/step ratio: must be at least 1");
        if (dem_.sim.time_step > 0)
          throw InputError("Time stepping/time step: must be 0 (automatic) in this scene");
      }

      struct Record
      {
        double t, f_top, f_bottom;
      };

      struct Run
      {
        double                          dt0 = 0, dt_crit = 0, dt_before_bonds = 0;
        double                          dt_min = HUGE_VAL, dt_max = 0;
        double                          dt_expected = 0;
        long                            bonds = 0, steps = 0;
        std::vector<Record>             records;
        std::vector<dem::Balls::Record> final_balls;
      };

      /// One run; dt = 0: the automatic step.
      Run
      run_once(const RunContext &ctx, double dt, bool check_estimate)
      {
        Run                       out;
        dem::SimulationParameters p = dem_.sim;
        p.time_step                 = dt;
        dem::Simulation sim(ctx.comm, block_domain(block_), p, dem_.ball_law, dem_.wall_law);
        for (const auto &b : block_.balls())
          sim.add_ball(b);
        add_platens(sim, block_, 0, speed_);
        sim.setup();
        out.dt_before_bonds = sim.critical_time_step();
        // bonds only between the touching balls of the lower rows (the others have gaps)
        out.bonds =
          sim.install_bonds(bonds_.law, bonds_.strengths, 1e-9 * block_.radius, bonds_.contact());
        out.dt0     = sim.time_step();
        out.dt_crit = sim.critical_time_step();
        if (check_estimate)
          out.dt_expected = brute_force_estimate(sim);
        const double T = disp_ / speed_;
        Progress     progress(ctx.comm, dem_.progress_interval_s);
        // Each step is a diagnostic step (cycle(1)), so the platen forces are known every
        // step: they are recorded as their means over each record interval (impulse / time),
        // since the balls next to the stiff platens rattle at their own high frequency and
        // stress waves cross the block while the load builds up.
        double t_prev = 0;
        for (long k = 1; k <= records_; ++k)
          {
            const double tk      = T * double(k) / records_;
            double       impulse = 0, impulse_floor = 0;
            while (sim.time() < tk * (1 - 1e-12))
              {
                const double dt_step = sim.time_step();
                sim.cycle(1);
                impulse += sim.walls()[1].normal_force() * dt_step;
                impulse_floor += sim.walls()[0].normal_force() * dt_step;
                out.dt_min = std::min(out.dt_min, sim.time_step());
                out.dt_max = std::max(out.dt_max, sim.time_step());
                if (sim.step() % 1000 == 0)
                  progress.update(sim, sim.time() / T);
              }
            out.records.push_back(
              {sim.time(), impulse / (sim.time() - t_prev), impulse_floor / (sim.time() - t_prev)});
            t_prev = sim.time();
          }
        out.steps       = static_cast<long>(sim.step());
        out.final_balls = sim.gather_balls();
        return out;
      }

      /// PFC's estimate by brute force over all pairs (rank 0; the engine's rule,
      /// simulation.cc): per ball sqrt(m / sum k) and sqrt(I / sum k_rot) over the pairs
      /// within the skin (k_n + k_s of the contact law), the bonds ((kbar_n + kbar_s) A;
      /// kbar_n I + kbar_s A R^2) and the walls within the skin (k_n + k_s of the wall law).
      double
      brute_force_estimate(dem::Simulation &sim) const
      {
        const auto   balls = sim.gather_balls();
        const auto  &cl    = std::get<dem::LinearLaw>(dem_.ball_law);
        const auto  &wl    = std::get<dem::LinearLaw>(dem_.wall_law);
        const double skin = sim.skin(), L = block_.width();
        double       dt = HUGE_VAL;
        for (std::size_t i = 0; i < balls.size(); ++i)
          {
            const auto &a  = balls[i];
            double      kt = 0, kr = 0;
            for (std::size_t j = 0; j < balls.size(); ++j)
              {
                if (j == i)
                  continue;
                Vec2 d = balls[j].x - a.x;
                d.x() -= L * std::round(d.x() / L);
                const double gap = d.norm() - a.radius - balls[j].radius;
                if (gap < skin)
                  {
                    kt += cl.kn + cl.ks;
                    kr += cl.ks * a.radius * a.radius;
                  }
                if (gap < 1e-9 * block_.radius)
                  {
                    const auto s = bonds_.law.section(a.radius, balls[j].radius);
                    kt += (s.kn + s.ks) * s.area;
                    kr += s.kn * s.inertia + s.ks * s.area * a.radius * a.radius;
                  }
              }
            for (const auto &w : sim.walls())
              {
                Vec2 n;
                if (w.distance(a.x, n) < a.radius + skin)
                  {
                    kt += wl.kn + wl.ks;
                    kr += wl.ks * a.radius * a.radius;
                  }
              }
            dt = std::min({dt, std::sqrt(a.mass / kt), std::sqrt(a.inertia / kr)});
          }
        return dt;
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        const Run a = run_once(ctx, 0, true);
        ctx.pcout << "hard_stiffness_contrast: " << a.final_balls.size() << " balls, " << a.bonds
                  << " bonds; critical step " << a.dt_before_bonds << " s before the bonds, "
                  << a.dt_crit << " s with them (brute force " << a.dt_expected
                  << " s); automatic step " << a.dt0 << " s, " << a.steps << " steps" << std::endl;
        const Run b = run_once(ctx, a.dt0 / ratio_, false);
        ctx.pcout << "hard_stiffness_contrast: reference at dt/" << ratio_ << ": " << b.steps
                  << " steps" << std::endl;

        CsvWriter csv(ctx.output_dir / "history.csv",
                      {"t",
                       "top_force_mean_N",
                       "top_force_mean_small_step_N",
                       "bottom_force_mean_N",
                       "bottom_force_mean_small_step_N"},
                      ctx.comm);
        double    max_force_diff = 0, f_scale = 0;
        for (std::size_t k = 0; k < a.records.size(); ++k)
          {
            const auto &r = a.records[k], &s = b.records[k];
            csv.row({r.t, r.f_top, s.f_top, r.f_bottom, s.f_bottom});
            f_scale = std::max(f_scale, std::abs(s.f_top));
          }
        // relative to the final force, at every record with at least 10 % of it
        for (std::size_t k = 0; k < a.records.size(); ++k)
          {
            const auto &r = a.records[k], &s = b.records[k];
            if (std::abs(s.f_top) < 0.1 * f_scale)
              continue;
            max_force_diff = std::max({max_force_diff,
                                       std::abs(r.f_top / s.f_top - 1),
                                       std::abs(r.f_bottom / s.f_bottom - 1)});
          }
        double       max_dx = 0, max_disp = 0, max_bonded_disp_diff = 0, max_bonded_disp = 0;
        const auto   start = block_.balls();
        const double L     = block_.width();
        for (std::size_t k = 0; k < a.final_balls.size() && k < b.final_balls.size(); ++k)
          {
            Vec2 d = a.final_balls[k].x - b.final_balls[k].x;
            d.x() -= L * std::round(d.x() / L);
            Vec2 u = b.final_balls[k].x - start[k].x;
            u.x() -= L * std::round(u.x() / L);
            max_dx   = std::max(max_dx, d.norm());
            max_disp = std::max(max_disp, u.norm());
            if (static_cast<long>(k) < block_.bonded_rows * block_.columns)
              {
                max_bonded_disp_diff = std::max(max_bonded_disp_diff, d.norm());
                max_bonded_disp      = std::max(max_bonded_disp, u.norm());
              }
          }
        const auto &cl  = std::get<dem::LinearLaw>(dem_.ball_law);
        const auto &wl  = std::get<dem::LinearLaw>(dem_.wall_law);
        const auto  sec = bonds_.law.section(block_.radius, block_.radius);
        summary.set("balls", static_cast<long>(a.final_balls.size()));
        summary.set("bonds", a.bonds);
        summary.set("contact_normal_stiffness", cl.kn);
        summary.set("wall_normal_stiffness", wl.kn);
        summary.set("bond_normal_stiffness", sec.kn * sec.area);
        summary.set("bond_shear_stiffness", sec.ks * sec.area);
        summary.set("critical_time_step_s", a.dt_crit);
        summary.set("critical_time_step_brute_force_s", a.dt_expected);
        summary.set("critical_time_step_relative_error", std::abs(a.dt_crit / a.dt_expected - 1));
        summary.set("critical_time_step_before_bonds_s", a.dt_before_bonds);
        summary.set("time_step_s", a.dt0);
        summary.set("time_step_min_s", a.dt_min);
        summary.set("time_step_max_s", a.dt_max);
        summary.set("time_step_reference_s", a.dt0 / ratio_);
        summary.set("steps", a.steps);
        summary.set("steps_reference", b.steps);
        summary.set("top_force_N", a.records.back().f_top);
        summary.set("top_force_reference_N", b.records.back().f_top);
        summary.set("bottom_force_N", a.records.back().f_bottom);
        summary.set("force_max_relative_difference", max_force_diff);
        summary.set("position_max_difference_m", max_dx);
        summary.set("displacement_max_m", max_disp);
        summary.set("position_max_difference_over_displacement", max_dx / max_disp);
        summary.set("bonded_position_max_difference_over_displacement",
                    max_bonded_disp > 0 ? max_bonded_disp_diff / max_bonded_disp : 0.0);
        ctx.pcout << "hard_stiffness_contrast: top platen force " << a.records.back().f_top
                  << " N (reference " << b.records.back().f_top
                  << " N); largest relative force difference " << max_force_diff
                  << "; positions differ by at most " << max_dx / max_disp
                  << " of the largest displacement" << std::endl;
      }

    private:
      /// Bonds of 1e11 N/m between balls of 1e8 N/m contacts, unbreakable.
      ParameterBlock
      bonds_block()
      {
        return bond_block(bonds_, block_bonds("1e11", "10", "1e300", "0"));
      }

      DemConfig    dem_;
      Block        block_;
      BondSettings bonds_;
      double       speed_ = 0, disp_ = 0, ratio_ = 10;
      long         records_ = 5;
    };

    // ------------------------------------------------------------ hard_avalanche
    class AvalancheScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        // Lac du Bonnet-like contacts and bonds (lab scene, REFERENCE.md 5)
        DemDefaults d;
        d.normal_stiffness = 6.2e10;
        d.shear_stiffness  = 2.48e10;
        d.friction         = 0.5;
        d.local_damping    = 0.3;
        declare_dem_parameters(prm, d);
        Block b;
        b.columns = 40, b.rows = 46, b.bonded_rows = 46, b.radius = 5e-4, b.density = 2630;
        declare_block(prm, b);
        bonds_block().declare(prm);
        prm.enter_subsection("Loading");
        prm.declare_entry("platen speed",
                          "0.05",
                          dealii::Patterns::Double(),
                          "Speed of each platen toward the other (m/s).");
        prm.declare_entry("post-peak fraction",
                          "0.2",
                          dealii::Patterns::Double(),
                          "Stop when the platen force has fallen below this fraction of the "
                          "peak.");
        prm.declare_entry("maximum strain", "0.01", dealii::Patterns::Double(), "");
        prm.declare_entry("record interval", "100", dealii::Patterns::Integer(1), "steps");
        prm.declare_entry("extra records",
                          "10",
                          dealii::Patterns::Integer(0),
                          "Records run after the stop criterion is met.");
        prm.declare_entry("energy guard",
                          "0.1",
                          dealii::Patterns::Double(0),
                          "Stop the run when the energy balance at a record is off by more than "
                          "this fraction of the platens' work (0 = off): energy created by an "
                          "integration above its stability limit (the spin mode of bonded "
                          "discs grows while the bonds it breaks keep the moves small, so the "
                          "move guards do not see it).");
        prm.declare_entry("periodic sides",
                          "false",
                          dealii::Patterns::Bool(),
                          "false: free sides (a UCS test; failure spreads from the edges). "
                          "true: periodic in x (uniaxial strain): every bond of a kind carries "
                          "the same force, so they fail together, an avalanche.");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_                  = parse_dem_parameters(prm);
        dem_.sim.track_energy = true;
        prm.enter_subsection("Loading");
        const bool periodic = prm.get_bool("periodic sides");
        prm.leave_subsection();
        block_ = parse_block(prm, periodic);
        bonds_block().parse(prm);
        prm.enter_subsection("Loading");
        speed_         = prm.get_double("platen speed");
        post_peak_     = prm.get_double("post-peak fraction");
        max_strain_    = prm.get_double("maximum strain");
        every_         = prm.get_integer("record interval");
        extra_records_ = prm.get_integer("extra records");
        energy_guard_  = prm.get_double("energy guard");
        prm.leave_subsection();
        require_positive("Loading/platen speed", speed_);
        require_positive("Loading/maximum strain", max_strain_);
        if (!(post_peak_ > 0 && post_peak_ < 1))
          throw InputError("Loading/post-peak fraction: must be in (0, 1)");
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        dem::Simulation sim(ctx.comm, block_domain(block_), dem_.sim, dem_.ball_law, dem_.wall_law);
        for (const auto &b : block_.balls())
          sim.add_ball(b);
        add_platens(sim, block_, speed_, speed_);
        sim.setup();
        const long bonds0 =
          sim.install_bonds(bonds_.law, bonds_.strengths, 1e-9 * block_.radius, bonds_.contact());
        ctx.pcout << "hard_avalanche: " << sim.total_balls() << " balls, " << bonds0
                  << " bonds, dt = " << sim.time_step() << " s" << std::endl;
        sim.cycle(1);
        // the balance starts from the state after the first step (strain energy of any
        // initial overlap included)
        const dem::Diagnostics d0 = sim.diagnostics();
        const Records          r  = crush(ctx, sim, d0);
        report(ctx, sim, d0, r, bonds0, summary);
      }

    private:
      /// What the loading records: the series of energy.csv's balance and the peak.
      struct Records
      {
        std::vector<double> strain, force, resid, works;
        double              peak = 0, w_peak = 0, ke_max = 0;
        std::uint64_t       peak_step = 0;
      };

      /// The right-hand side of the energy balance since the state d0: strain, kinetic,
      /// local damping, slip, viscous and broken-bond energies.
      static double
      balance_rhs(const dem::Diagnostics &d, const dem::Diagnostics &d0)
      {
        return (d.strain_energy - d0.strain_energy) + (d.kinetic_energy - d0.kinetic_energy) +
               (d.damping_work - d0.damping_work) + (d.slip_work - d0.slip_work) +
               (d.viscous_work - d0.viscous_work) + (d.bond_break_energy - d0.bond_break_energy);
      }

      /// Phase 1: the platens crush the block past its peak (and Loading/extra records more
      /// records); a row of energy.csv every Loading/record interval steps. A balance off by
      /// more than Loading/energy guard stops the run.
      Records
      crush(const RunContext &ctx, dem::Simulation &sim, const dem::Diagnostics &d0) const
      {
        const double H0     = block_.top() + block_.radius;
        auto         rhs_of = [&](const dem::Diagnostics &d) { return balance_rhs(d, d0); };
        CsvWriter    csv(ctx.output_dir / "energy.csv",
                      {"step",
                          "t",
                          "axial_strain",
                          "platen_force_N",
                          "bonds",
                          "boundary_work_J",
                          "strain_J",
                          "kinetic_J",
                          "local_damping_J",
                          "slip_J",
                          "viscous_J",
                          "broken_bonds_J",
                          "residual_J",
                          "residual_relative"},
                      ctx.comm);
        Progress     progress(ctx.comm, dem_.progress_interval_s);
        Records      r;
        double      &peak = r.peak, &w_peak = r.w_peak, &ke_max = r.ke_max;
        auto        &strain = r.strain, &force = r.force, &resid = r.resid, &works = r.works;
        auto        &peak_step  = r.peak_step;
        long         after_peak = -1;
        while (true)
          {
            sim.cycle(every_);
            const auto  &d   = sim.diagnostics();
            const auto  &w   = sim.walls();
            const double F   = 0.5 * (w[0].normal_force() + w[1].normal_force());
            const double H   = w[1].p0.y() - w[0].p0.y();
            const double eps = (H0 - H) / H0;
            const double W   = d.boundary_work - d0.boundary_work;
            const double res = W - rhs_of(d);
            const double rel = W > 0 ? res / W : 0.0;
            csv.row({double(d.step),
                     d.time,
                     eps,
                     F,
                     double(d.bonds),
                     W,
                     d.strain_energy - d0.strain_energy,
                     d.kinetic_energy,
                     d.damping_work - d0.damping_work,
                     d.slip_work - d0.slip_work,
                     d.viscous_work - d0.viscous_work,
                     d.bond_break_energy - d0.bond_break_energy,
                     res,
                     rel});
            strain.push_back(eps);
            force.push_back(F);
            resid.push_back(rel);
            works.push_back(W);
            if (energy_guard_ > 0 && std::abs(rel) > energy_guard_)
              {
                std::ostringstream m;
                m << "step " << d.step << ": the energy balance is off by " << 100 * rel
                  << " % of the platens' work (Loading/energy guard " << energy_guard_
                  << "): the time step " << sim.time_step()
                  << " s is above the stability limit (energy is created), or energy enters "
                     "that the balance does not count";
                throw dem::GuardError(m.str());
              }
            ke_max = std::max(ke_max, d.kinetic_energy);
            if (F > peak)
              {
                peak      = F;
                w_peak    = W;
                peak_step = d.step;
              }
            progress.update(sim, std::min(1.0, eps / max_strain_));
            // past the peak: a few more records, so that the avalanche runs its course
            if (after_peak < 0 && ((peak > 0 && F < post_peak_ * peak) || eps > max_strain_))
              after_peak = 0;
            if (after_peak >= 0 && after_peak++ >= extra_records_)
              break;
          }
        return r;
      }

      /// The largest number of bonds broken within `window` steps, and the step that window
      /// starts at.
      static std::pair<long, long>
      largest_burst(const std::vector<dem::Crack> &cracks, long window)
      {
        long burst = 0, burst_step = 0;
        if (!cracks.empty())
          for (std::size_t i = 0, j = 0; j < cracks.size(); ++j)
            {
              while (cracks[j].step - cracks[i].step >= static_cast<std::uint64_t>(window))
                ++i;
              if (static_cast<long>(j - i + 1) > burst)
                {
                  burst      = static_cast<long>(j - i + 1);
                  burst_step = static_cast<long>(cracks[i].step);
                }
            }
        return {burst, burst_step};
      }

      /// Phase 2: the energy balance, the peak and the avalanche (most bonds broken within 10
      /// and 100 steps) in the summary; the residual's plot.
      void
      report(const RunContext       &ctx,
             dem::Simulation        &sim,
             const dem::Diagnostics &d0,
             const Records          &r,
             long                    bonds0,
             Summary                &summary) const
      {
        auto         rhs_of = [&](const dem::Diagnostics &d) { return balance_rhs(d, d0); };
        const auto  &strain = r.strain, &resid = r.resid, &works = r.works;
        const double peak = r.peak, w_peak = r.w_peak, ke_max = r.ke_max;
        const auto   peak_step = r.peak_step;
        double       max_rel   = 0;
        const auto  &d         = sim.diagnostics();
        const double W         = d.boundary_work - d0.boundary_work;
        const double res       = W - rhs_of(d);
        // largest |residual| / W over the records once the platens have done 1 % of the work
        // at the peak (before that W is small and its relative residual meaningless)
        for (std::size_t k = 0; k < resid.size(); ++k)
          if (works[k] >= 0.01 * w_peak)
            max_rel = std::max(max_rel, std::abs(resid[k]));
        const auto cracks = sim.gather_cracks();
        // the avalanche: most bonds broken within a window of `window` steps
        const long window              = 10;
        const auto [burst, burst_step] = largest_burst(cracks, window);
        const long burst_100           = largest_burst(cracks, 100).first;
        summary.set("balls", sim.total_balls());
        summary.set("bonds_installed", bonds0);
        summary.set("bonds_broken", static_cast<long>(cracks.size()));
        summary.set("bonds_broken_max_in_10_steps", burst);
        summary.set("bonds_broken_max_in_100_steps", burst_100);
        summary.set("burst_step", burst_step);
        summary.set("peak_step", static_cast<long>(peak_step));
        summary.set("time_step_s", sim.time_step());
        summary.set("steps", static_cast<long>(sim.step()));
        summary.set("peak_stress_MPa", peak / block_.width() / 1e6);
        summary.set("boundary_work_J", W);
        summary.set("boundary_work_at_peak_J", w_peak);
        summary.set("strain_energy_J", d.strain_energy - d0.strain_energy);
        summary.set("kinetic_energy_J", d.kinetic_energy);
        summary.set("kinetic_energy_max_J", ke_max);
        summary.set("local_damping_J", d.damping_work - d0.damping_work);
        summary.set("slip_J", d.slip_work - d0.slip_work);
        summary.set("viscous_J", d.viscous_work - d0.viscous_work);
        summary.set("broken_bonds_J", d.bond_break_energy - d0.bond_break_energy);
        summary.set("energy_residual_J", res);
        summary.set("energy_residual_relative_final", W > 0 ? res / W : 0.0);
        summary.set("energy_residual_relative_max", max_rel);
        ctx.pcout << "hard_avalanche: peak " << peak / block_.width() / 1e6 << " MPa at step "
                  << peak_step << "; " << cracks.size() << " of " << bonds0
                  << " bonds broken, at most " << burst << " within " << window << " steps (step "
                  << burst_step << "); platen work " << W << " J, residual " << res / W
                  << " (largest " << max_rel << ")" << std::endl;
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          write_svg_plot(ctx.output_dir / "energy_residual.svg",
                         {"Bond avalanche: energy residual / platen work",
                          "axial strain",
                          "residual"},
                         {{"(W - sum) / W", strain, resid}});
      }

      /// Lac du Bonnet-like bonds, strengths 100 +- 10 MPa.
      ParameterBlock
      bonds_block()
      {
        return bond_block(bonds_, block_bonds("62e9", "2.5", "100e6", "10e6"));
      }

      DemConfig    dem_;
      Block        block_;
      BondSettings bonds_;
      double       speed_ = 0, post_peak_ = 0, max_strain_ = 0;
      unsigned int every_         = 100;
      long         extra_records_ = 10;
      double       energy_guard_  = 0.1;
    };
  } // namespace

  namespace
  {
    const SceneRegistration stiffness_contrast_registration(
      "hard_stiffness_contrast",
      "bonds 1e11 N/m beside contacts 1e8 N/m: the step adapts, dt/10 agrees",
      make_scene<StiffnessContrastScene>);
  } // namespace
  namespace
  {
    const SceneRegistration avalanche_registration(
      "hard_avalanche",
      "bonded block crushed past its peak: energy balance of the bond avalanche",
      make_scene<AvalancheScene>);
  } // namespace
} // namespace cairn
