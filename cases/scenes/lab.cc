// Virtual laboratory tests on a bonded-particle specimen (Potyondy & Cundall 2004):
// specimen genesis (with linear contacts of the Contact stiffnesses whatever the model, as
// the tunnel's: every contact model is tested on the same packing) or a saved specimen,
// bonds (Bonds/type: parallel, contact or flat joint) installed at the isotropic stress,
// then one of
//   uniaxial:  platens at a set strain rate, no lateral walls;
//   biaxial:   the same with servo side walls holding a confining stress;
//   brazilian: a disc cut from the specimen, diametral compression between two platens,
//              tensile strength 2 F_peak / (pi D t);
//   creep:     uniaxial loading up to a set stress, then that stress held by servo platens
//              while physical time advances by creep steps (dem/creep.h): strain and cracks
//              against time in creep.csv (viscoelastic contacts creep; parallel bonds with
//              Bonds/corrosion beta1 > 0 shrink by stress corrosion and break: static
//              fatigue, cases/lab/static_fatigue.prm, with any contact law).
// Strains come from the least-squares affine fit of the ball displacements in the
// measurement region (the central 80 % of the specimen), stresses from the platen forces and
// from the Love-Weber average in the same region. Compression positive in all outputs.
#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>

#include "cases/driver/checkpoint.h"
#include "cases/driver/creep_parameters.h"
#include "cases/driver/creep_report.h"
#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "cases/scenes/lab_readings.h"
#include "dem/creep.h"
#include "dem/error.h"
#include "dem/lab/genesis.h"
#include "dem/lab/moduli.h"

namespace cairn
{
  namespace
  {
    using dem::Vec2;

    /// Slope of y against x (least squares).
    double
    slope(const std::vector<double> &x, const std::vector<double> &y)
    {
      const double n  = x.size();
      double       sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
      const double d = n * sxx - sx * sx;
      return d != 0 ? (n * sxy - sx * sy) / d : 0.0;
    }

    /// The scene's state between the phases of a test, and what a checkpoint keeps of it.
    struct LabState
    {
      Vec2                lo, hi, c;      ///< the specimen box and its centre
      Vec2                dlo, dhi;       ///< the simulation's domain
      double              W0 = 0, H0 = 0; ///< the box's size when the bonds are installed
      double              D        = 0;   ///< the Brazilian disc's diameter
      double              porosity = 0, specimen_porosity = 0, interior_porosity = 0;
      double              genesis_stress = NAN; ///< Pa, the genesis' final mean stress; NaN: loaded
      long                n_bonds        = 0;
      std::vector<Vec2>   x0; ///< reference positions of the strain fit (rank 0)
      std::vector<double> e_ax, e_lat, s_ax, cracks_n, e_pl;
      std::vector<double> e_lat_walls; ///< biaxial: lateral strain from the side walls
      double              peak = 0, peak_force = 0;
      std::size_t         peak_index    = 0;
      std::uint64_t       history_bytes = 0; ///< length of history.csv at the checkpoint
      std::vector<std::pair<double, std::string>> vtk_entries;

      /// The checkpoint's scene bytes, with the length of history.csv and the ParaView
      /// snapshots so far.
      void
      write(dem::ByteWriter &w, CsvWriter &history, const BallVtkSeries &vtk) const
      {
        write(w, history.bytes(), vtk.entries());
      }

      /// The same with history.csv's length and the snapshots given (before the loading:
      /// none).
      void
      write(dem::ByteWriter                                   &w,
            const std::uint64_t                                history_length,
            const std::vector<std::pair<double, std::string>> &snapshots) const
      {
        w.put(lo);
        w.put(hi);
        w.put(c);
        w.put(dlo);
        w.put(dhi);
        w.put(D);
        w.put(porosity);
        w.put(specimen_porosity);
        w.put(interior_porosity);
        w.put(n_bonds);
        w.put(x0);
        w.put(e_pl);
        w.put(e_ax);
        w.put(e_lat);
        w.put(e_lat_walls);
        w.put(s_ax);
        w.put(cracks_n);
        w.put(peak);
        w.put(peak_force);
        w.put(static_cast<std::uint64_t>(peak_index));
        w.put(history_length);
        w.put(static_cast<std::uint64_t>(snapshots.size()));
        for (const auto &entry : snapshots)
          {
            w.put(entry.first);
            w.put(entry.second);
          }
        w.put(genesis_stress);
      }

      void
      read(dem::ByteReader r)
      {
        r.get(lo);
        r.get(hi);
        r.get(c);
        r.get(dlo);
        r.get(dhi);
        r.get(D);
        r.get(porosity);
        r.get(specimen_porosity);
        r.get(interior_porosity);
        r.get(n_bonds);
        r.get(x0);
        r.get(e_pl);
        r.get(e_ax);
        r.get(e_lat);
        r.get(e_lat_walls);
        r.get(s_ax);
        r.get(cracks_n);
        r.get(peak);
        r.get(peak_force);
        peak_index = r.get<std::uint64_t>();
        r.get(history_bytes);
        vtk_entries.resize(r.get<std::uint64_t>());
        for (auto &e : vtk_entries)
          {
            r.get(e.first);
            r.get(e.second);
          }
        if (!r.at_end()) // a checkpoint without the genesis stress: NaN, as for a loaded one
          r.get(genesis_stress);
      }
    };

    class LabScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        // Lac du Bonnet granite of Potyondy & Cundall (2004), REFERENCE.md 5:
        // E_c = 62 GPa gives k_n = t E_c = 6.2e10 N/m; k_n/k_s = 2.5.
        DemDefaults d;
        d.normal_stiffness = 6.2e10;
        d.shear_stiffness  = 2.48e10;
        d.friction         = 0.5;
        d.local_damping    = 0.7;
        declare_dem_parameters(prm, d);
        specimen_block(specimen_).declare(prm);
        bond_block(bonds_).declare(prm);
        test_block().declare(prm);
        creep_block(creep_, creep_defaults()).declare(prm);
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        specimen_block(specimen_).parse(prm);
        bond_block(bonds_).parse(prm);
        test_block().parse(prm);
        creep_block(creep_, creep_defaults()).parse(prm);
        check_bond_settings(bonds_, dem_.ball_law);
        require_positive("Test/platen speed", speed_);
        require_non_negative("Test/confinement", confine_);
        require_positive("Test/maximum strain", max_strain_);
        if (!(post_peak_ > 0 && post_peak_ < 1))
          throw InputError("Test/post-peak fraction: must be in (0, 1)");
        require_positive("Test/creep stress", creep_stress_);
        if (!specimen_.load_from.empty() && !std::filesystem::exists(specimen_.load_from))
          throw InputError("Specimen/load from: no such file " + specimen_.load_from);
      }

      /// Checkpoints between records (the scene state: LabState), at the safe points of
      /// the specimen genesis (its own state: dem::GenesisCheckpoints) and between the chunks
      /// of the platens' seating (phase "seating": the chunk to run next, then LabState).
      bool
      resumable() const override
      {
        return true;
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        Progress      progress(ctx.comm, dem_.progress_interval_s);
        Checkpointer *checkpoint = ctx.checkpoint;
        // Resuming the loading, or the seating (from its chunk); a checkpoint of the genesis
        // resumes in prepare_specimen().
        const bool resuming = checkpoint && checkpoint->resuming_main();
        const bool resuming_seating =
          checkpoint && checkpoint->resuming() && checkpoint->resumed_phase() == seating_phase;
        LabState                        state;
        std::vector<dem::Balls::Record> balls;
        int                             seating_chunk = 0;
        if (resuming)
          {
            state.read(checkpoint->scene_state());
            ctx.pcout << "lab: resuming at step " << checkpoint->resumed_step() << std::endl;
          }
        else if (resuming_seating)
          {
            dem::ByteReader saved = checkpoint->scene_state();
            seating_chunk         = saved.get<std::int32_t>();
            state.read(saved);
            ctx.pcout << "lab: resuming the platens' seating at step " << checkpoint->resumed_step()
                      << " (chunk " << seating_chunk << ")" << std::endl;
          }
        else
          balls = prepare_specimen(ctx, progress, state);
        // A specimen cut from a tiled periodic cell has rough faces: platens and side walls
        // are put at the ball extents and seated with servo control at the isotropic stress
        // before the bonds are installed, as the walls of a walled genesis are.
        const bool seat = specimen_.container == "periodic" && type_ != "brazilian";
        if (seat && !resuming && !resuming_seating)
          fit_box_to_balls(balls, state);
        dem::Simulation sim(ctx.comm,
                            domain(state, resuming || resuming_seating),
                            dem_.sim,
                            dem_.ball_law,
                            dem_.wall_law);
        add_walls(sim, state, seat);
        if (resuming || resuming_seating)
          checkpoint->restore(sim);
        if (!resuming)
          {
            if (!resuming_seating)
              {
                for (const auto &b : balls)
                  sim.add_ball(b);
                sim.setup();
                for (auto &w : sim.walls())
                  if (w.servo)
                    w.max_speed = 1e-4 * specimen_.genesis.rmin / sim.time_step();
              }
            if (seat)
              seat_platens(ctx, sim, progress, state, resuming_seating, seating_chunk);
            state.c       = 0.5 * (state.lo + state.hi);
            state.n_bonds = install_bonds(sim, bonds_);
          }
        ctx.pcout << "lab: " << type_ << " test, " << sim.total_balls() << " balls, "
                  << state.n_bonds << " bonds, dt = " << sim.time_step() << " s" << std::endl;
        if (!resuming)
          for (const auto &b : sim.gather_balls())
            state.x0.push_back(b.x);
        load(ctx, sim, progress, state);
        if (type_ == "creep")
          hold(ctx, sim, state, summary);
        report(ctx, sim, state, summary);
      }

    private:
      /// The checkpoints' phase of the platens' seating (the scene bytes: the chunk to run
      /// next, then LabState).
      static constexpr const char *seating_phase = "seating";

      /// The Test entries.
      ParameterBlock
      test_block()
      {
        using dealii::Patterns::Double;
        ParameterBlock b("Test");
        b.add("type",
              type_,
              "uniaxial",
              dealii::Patterns::Selection("uniaxial|biaxial|brazilian|creep"),
              "creep: uniaxial loading to Test/creep stress, then that stress held for "
              "Creep/duration of physical time.");
        b.add(
          "platen speed", speed_, "0.05", Double(), "Speed of each platen toward the other (m/s).");
        b.add(
          "confinement", confine_, "1e6", Double(), "Confining stress of the biaxial test (Pa).");
        b.add("post-peak fraction",
              post_peak_,
              "0.7",
              Double(),
              "Stop when the stress has fallen below this fraction of the peak.");
        b.add("maximum strain",
              max_strain_,
              "0.02",
              Double(),
              "Stop at this axial strain (platens) in any case.");
        b.add("record interval", every_, "500", dealii::Patterns::Integer(1), "steps");
        b.add("creep stress",
              creep_stress_,
              "100e6",
              Double(),
              "Axial stress the creep test loads to and then holds (Pa).");
        return b;
      }

      /// The Creep entries' defaults of the lab's creep test: a first step of 1 s, equilibria to
      /// 1e-5 (a test of thousands of balls; the creep assembly's 1e-7 is for a closed form).
      static CreepDefaults
      creep_defaults()
      {
        CreepDefaults d;
        d.duration                  = "2592000";
        d.initial_step              = "1";
        d.equilibrium_ratio         = "1e-5";
        d.maximum_equilibrium_steps = "200000";
        return d;
      }

      /// Phase 1: the specimen, made by genesis or loaded (and saved if asked), its
      /// porosities and box in `state`; the Brazilian disc cut from it. Returns its balls.
      std::vector<dem::Balls::Record>
      prepare_specimen(const RunContext &ctx, Progress &progress, LabState &state) const
      {
        const std::string &save = specimen_.save_to, &load = specimen_.load_from;
        dem::Specimen      sp;
        const std::string  save_path = save.empty() || std::filesystem::path(save).is_absolute() ?
                                         save :
                                         (ctx.output_dir / save).string();
        if (!save_path.empty())
          {
            // Before a genesis of minutes: the folder the specimen goes to must exist.
            std::error_code ec;
            const auto      folder = std::filesystem::path(save_path).parent_path();
            if (!folder.empty() && !std::filesystem::is_directory(folder) &&
                !std::filesystem::create_directories(folder, ec))
              throw InputError("Specimen/save to: cannot create the folder " + folder.string() +
                               (ec ? " (" + ec.message() + ")" : std::string()));
          }
        if (!load.empty())
          sp = dem::load_specimen(load);
        else
          {
            // Checkpoints at the genesis' safe points (Checkpoint/interval, a signal).
            const dem::GenesisCheckpoints  genesis = genesis_checkpoints(ctx.checkpoint);
            const dem::GenesisCheckpoints *hooks   = ctx.checkpoint ? &genesis : nullptr;
            if (!genesis.saved.empty())
              ctx.pcout << "lab: resuming the specimen genesis at step "
                        << ctx.checkpoint->resumed_step() << std::endl;
            else
              ctx.pcout << "lab: specimen genesis ..." << std::endl;
            auto report = [&](const dem::Simulation &s, const char *phase) {
              progress.update(s, -1, phase);
            };
            if (specimen_.container == "periodic")
              sp = periodic_specimen(ctx, report, hooks);
            else
              sp = dem::make_specimen(ctx.comm,
                                      specimen_.genesis,
                                      dem_.sim,
                                      dem_.genesis_law,
                                      dem_.genesis_wall_law,
                                      report,
                                      hooks);
            if (ctx.checkpoint)
              ctx.checkpoint->begin_phase(""); // the test's own simulation from here
            ctx.pcout << "lab: " << sp.balls.size() << " balls, porosity " << sp.porosity << ", "
                      << sp.floaters_removed << " floaters removed"
                      << (specimen_.genesis.keep_floaters ?
                            ", " + std::to_string(sp.floaters_grown) + " grown to touch" :
                            std::string())
                      << ", " << sp.steps << " steps, box " << (sp.hi - sp.lo).transpose() << " m"
                      << std::endl;
            state.genesis_stress = sp.mean_stress;
          }
        if (!save_path.empty())
          dem::save_specimen(save_path, sp, ctx.comm);
        state.specimen_porosity = dem::porosity(sp.balls, sp.lo, sp.hi);
        state.interior_porosity =
          dem::porosity_in(sp.balls, sp.lo + 0.1 * (sp.hi - sp.lo), sp.hi - 0.1 * (sp.hi - sp.lo));

        Vec2 &lo = state.lo, &hi = state.hi, &c = state.c;
        lo                                    = sp.lo;
        hi                                    = sp.hi;
        c                                     = 0.5 * (lo + hi);
        state.porosity                        = sp.porosity;
        std::vector<dem::Balls::Record> balls = sp.balls;
        if (type_ == "brazilian")
          {
            // The disc: balls wholly inside the inscribed circle.
            const double D = state.D = std::min(hi.x() - lo.x(), hi.y() - lo.y());
            std::vector<dem::Balls::Record> disc;
            for (const auto &b : balls)
              if ((b.x - c).norm() + b.radius <= 0.5 * D)
                disc.push_back(b);
            balls      = disc;
            double top = -1e300, bottom = 1e300;
            for (const auto &b : balls)
              top    = std::max(top, b.x.y() + b.radius),
              bottom = std::min(bottom, b.x.y() - b.radius);
            lo = Vec2(c.x() - 0.5 * D, bottom);
            hi = Vec2(c.x() + 0.5 * D, top);
          }
        return balls;
      }

      /// The box of a specimen with rough faces: the extents of its balls.
      static void
      fit_box_to_balls(const std::vector<dem::Balls::Record> &balls, LabState &state)
      {
        state.lo = Vec2(1e300, 1e300);
        state.hi = -state.lo;
        for (const auto &b : balls)
          {
            state.lo = state.lo.cwiseMin(b.x - Vec2(b.radius, b.radius));
            state.hi = state.hi.cwiseMax(b.x + Vec2(b.radius, b.radius));
          }
      }

      /// The simulation's domain: the box and its size again on every side (kept in a
      /// checkpoint: a resumed run has the domain of the run it continues).
      static dem::Domain
      domain(LabState &state, bool resuming)
      {
        state.W0 = state.hi.x() - state.lo.x();
        state.H0 = state.hi.y() - state.lo.y();
        if (!resuming)
          {
            state.dlo = state.lo - Vec2(state.W0, state.H0);
            state.dhi = state.hi + Vec2(state.W0, state.H0);
          }
        dem::Domain d;
        d.lo = state.dlo;
        d.hi = state.dhi;
        return d;
      }

      /// Phase 2: the platens (moving toward each other) and, for the biaxial test or the
      /// seating of a rough specimen, the servo side walls. The same on a resumed run (the
      /// checkpoint then restores their state).
      void
      add_walls(dem::Simulation &sim, const LabState &state, bool seat) const
      {
        const Vec2  &lo = state.lo, &hi = state.hi;
        const double m = 0.5 * std::max(state.W0, state.H0);
        dem::Wall    bottom, top;
        bottom.p0       = Vec2(lo.x() - m, lo.y());
        bottom.p1       = Vec2(hi.x() + m, lo.y());
        top.p0          = Vec2(hi.x() + m, hi.y());
        top.p1          = Vec2(lo.x() - m, hi.y());
        bottom.velocity = Vec2(0, speed_);
        top.velocity    = Vec2(0, -speed_);
        sim.add_wall(bottom);
        sim.add_wall(top);
        if (type_ == "biaxial" || seat)
          {
            dem::Wall left, right;
            left.p0    = Vec2(lo.x(), hi.y() + m);
            left.p1    = Vec2(lo.x(), lo.y() - m);
            right.p0   = Vec2(hi.x(), lo.y() - m);
            right.p1   = Vec2(hi.x(), hi.y() + m);
            left.servo = right.servo = true;
            left.target_force = right.target_force = confine_ * state.H0;
            sim.add_wall(left);
            sim.add_wall(right);
          }
      }

      /// Phase 3 (a rough specimen): the four walls servo-controlled at the isotropic stress
      /// until the packing is seated, the box (`state`) taken from them; then the platens
      /// move at the test's speed and the side walls confine (biaxial) or leave. A safe point
      /// after every chunk but the last (a checkpoint of the phase "seating"); `resumed`: the
      /// simulation (its walls in servo and friction 0 included) and `state` restored from
      /// one, the seating goes on at chunk `first_chunk`.
      void
      seat_platens(const RunContext &ctx,
                   dem::Simulation  &sim,
                   Progress         &progress,
                   LabState         &state,
                   const bool        resumed,
                   const int         first_chunk) const
      {
        auto &w = sim.walls();
        if (!resumed)
          for (int k = 0; k < 2; ++k)
            {
              w[k].servo     = true;
              w[k].velocity  = Vec2::Zero();
              w[k].max_speed = 1e-4 * specimen_.genesis.rmin / sim.time_step();
            }
        const double s0 = specimen_.genesis.isotropic_stress;
        // Frictionless, as in genesis, so that the packing re-jams against flat walls (a
        // checkpoint of the seating has these coefficients too).
        sim.set_friction(0, 0);
        if (ctx.checkpoint)
          ctx.checkpoint->begin_phase(seating_phase);
        for (int chunk = first_chunk; chunk < 500; ++chunk)
          {
            const double Wn = w[3].p0.x() - w[2].p0.x(), Hn = w[1].p0.y() - w[0].p0.y();
            w[0].target_force = w[1].target_force = s0 * Wn;
            w[2].target_force = w[3].target_force = s0 * Hn;
            sim.cycle(200);
            progress.update(sim, -1);
            bool ok = sim.diagnostics().unbalanced_ratio < 1e-2;
            for (int k = 0; k < 4; ++k)
              ok = ok && std::abs(w[k].normal_force() / w[k].target_force - 1) < 0.1;
            if (ok && chunk >= 4)
              break;
            if (ctx.checkpoint)
              ctx.checkpoint->safe_point(sim, [&](dem::ByteWriter &bw) {
                bw.put(static_cast<std::int32_t>(chunk + 1));
                state.write(bw, 0, {});
              });
          }
        if (ctx.checkpoint)
          ctx.checkpoint->begin_phase(""); // the test's loading from here
        sim.set_friction(std::visit([](const auto &l) { return l.mu; }, dem_.ball_law),
                         std::visit([](const auto &l) { return l.mu; }, dem_.wall_law));
        state.lo        = Vec2(w[2].p0.x(), w[0].p0.y());
        state.hi        = Vec2(w[3].p0.x(), w[1].p0.y());
        const double W0 = state.W0 = state.hi.x() - state.lo.x();
        const double H0 = state.H0 = state.hi.y() - state.lo.y();
        ctx.pcout << "lab: platens seated at " << s0 / 1e6 << " MPa after " << sim.step()
                  << " steps, specimen " << W0 << " x " << H0 << " m" << std::endl;
        for (int k = 0; k < 2; ++k)
          {
            w[k].servo    = false;
            w[k].velocity = Vec2(0, k == 0 ? speed_ : -speed_);
          }
        if (type_ == "biaxial")
          w[2].target_force = w[3].target_force = confine_ * H0;
        else
          for (int k = 2; k < 4; ++k)
            {
              // The side walls leave: moved one width outward, at rest.
              const Vec2 away(k == 2 ? -W0 : W0, 0);
              w[k].servo    = false;
              w[k].velocity = Vec2::Zero();
              w[k].p0 += away;
              w[k].p1 += away;
            }
      }

      /// Phase 4: the loading, a record every `Test/record interval` steps (history.csv,
      /// the histories in `state`), until past the peak or at the maximum strain; a
      /// checkpoint may be written after each record.
      void
      load(const RunContext &ctx, dem::Simulation &sim, Progress &progress, LabState &state) const
      {
        const bool   resuming = ctx.checkpoint && ctx.checkpoint->resuming_main();
        const double W0 = state.W0, H0 = state.H0;
        // The measurement region: the central 80 % of the specimen.
        const Vec2 mlo = state.c - 0.4 * Vec2(W0, H0), mhi = state.c + 0.4 * Vec2(W0, H0);

        const bool               biaxial = type_ == "biaxial";
        std::vector<std::string> columns = {"step",
                                            "t",
                                            "axial_strain_platens",
                                            "axial_strain",
                                            "lateral_strain",
                                            "axial_stress_MPa",
                                            "axial_stress_love_weber_MPa",
                                            "lateral_stress_love_weber_MPa",
                                            "cracks_tension",
                                            "cracks_shear"};
        if (biaxial)
          columns.push_back("lateral_strain_walls");
        CsvWriter history =
          resuming ? CsvWriter(ctx.output_dir / "history.csv", ctx.comm, state.history_bytes) :
                     CsvWriter(ctx.output_dir / "history.csv", columns, ctx.comm);
        BallVtkSeries vtk(ctx.output_dir, ctx.comm);
        BondVtkSeries bond_vtk(ctx.output_dir, ctx.comm);
        if (resuming)
          vtk.restore_entries(state.vtk_entries);
        else
          {
            vtk.write(sim);
            bond_vtk.write(sim);
          }
        while (true)
          {
            sim.cycle(every_);
            auto        &walls = sim.walls();
            const double H     = walls[1].p0.y() - walls[0].p0.y();
            if (type_ == "biaxial")
              walls[2].target_force = walls[3].target_force = confine_ * H;
            const double F = 0.5 * (walls[0].normal_force() + walls[1].normal_force());
            const double sigma =
              type_ == "brazilian" ? 2 * F / (M_PI * state.D) : F / W0; // Pa, unit thickness
            const Vec2            e      = affine_strain(ctx, sim, state, mlo, mhi);
            const Eigen::Matrix2d lw     = sim.average_stress(mlo, mhi);
            const auto           &d      = sim.diagnostics();
            const double          eps_pl = (H0 - H) / H0;
            std::vector<double>   row    = {double(d.step),
                                            d.time,
                                            eps_pl,
                                            -e[1],
                                            -e[0],
                                            sigma / 1e6,
                                            -lw(1, 1) / 1e6,
                                            -lw(0, 0) / 1e6,
                                            double(d.cracks_tension),
                                            double(d.cracks_shear)};
            if (biaxial)
              {
                // PFC's wall-based lateral strain (compression positive: expansion < 0).
                const double Wn = walls[3].p0.x() - walls[2].p0.x();
                state.e_lat_walls.push_back((W0 - Wn) / W0);
                row.push_back(state.e_lat_walls.back());
              }
            history.row(row);
            state.e_pl.push_back(eps_pl);
            state.e_ax.push_back(-e[1]);
            state.e_lat.push_back(-e[0]);
            state.s_ax.push_back(sigma);
            state.cracks_n.push_back(d.cracks_tension + d.cracks_shear);
            if (sigma > state.peak)
              {
                state.peak       = sigma;
                state.peak_force = F;
                state.peak_index = state.s_ax.size() - 1;
              }
            progress.update(sim,
                            type_ == "creep" ? std::min(1.0, sigma / creep_stress_) :
                                               std::min(1.0, eps_pl / max_strain_));
            if (type_ == "creep" && sigma >= creep_stress_)
              break;
            // Past the peak: the stress has fallen below the set fraction of it after cracking
            // began in earnest, at least 0.5 % of the bonds broken (a macro-crack across the
            // specimen breaks about D / 2R of them, ~1 %): neither the early fluctuations of a
            // fresh specimen nor the crushing of the single ball a platen first touches on a
            // rough face (the Brazilian disc) are a peak.
            if ((state.peak > 0 && sigma < post_peak_ * state.peak &&
                 state.s_ax.size() > state.peak_index + 2 &&
                 d.cracks_tension + d.cracks_shear >= std::max(1.0, 0.005 * state.n_bonds)) ||
                eps_pl > max_strain_)
              break;
            if (ctx.checkpoint)
              ctx.checkpoint->safe_point(sim,
                                         [&](dem::ByteWriter &w) { state.write(w, history, vtk); });
          }
        vtk.write(sim);
        bond_vtk.write(sim);
      }

      /// The axial (y) and lateral (x) strains of the measurement region [mlo, mhi] (extension
      /// positive), from the least-squares affine fit of the ball displacements since the
      /// bonds were installed (gathered on rank 0, broadcast).
      static Vec2
      affine_strain(const RunContext      &ctx,
                    const dem::Simulation &sim,
                    const LabState        &state,
                    const Vec2            &mlo,
                    const Vec2            &mhi)
      {
        const auto all  = sim.gather_balls();
        double     e[2] = {0, 0};
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          {
            std::vector<double> px, ux, py, uy;
            for (std::size_t k = 0; k < all.size() && k < state.x0.size(); ++k)
              {
                const Vec2 &p = state.x0[k];
                if (p.x() < mlo.x() || p.x() > mhi.x() || p.y() < mlo.y() || p.y() > mhi.y())
                  continue;
                px.push_back(p.x());
                ux.push_back(all[k].x.x() - p.x());
                py.push_back(p.y());
                uy.push_back(all[k].x.y() - p.y());
              }
            e[0] = slope(px, ux);
            e[1] = slope(py, uy);
          }
        MPI_Bcast(e, 2, MPI_DOUBLE, 0, ctx.comm);
        return Vec2(e[0], e[1]);
      }

      /// Phase 4b (creep test): the platens become servo walls holding Test/creep stress, and
      /// physical time advances by creep steps, each followed by equilibrium (dem/creep.h),
      /// for Creep/duration or until the platens pass Test/maximum strain (creep rupture).
      /// A row of creep.csv after each creep step; strain and cracks against log time in
      /// creep.svg; the hold's figures in the summary.
      void
      hold(const RunContext &ctx, dem::Simulation &sim, LabState &state, Summary &summary) const
      {
        const bool   root = dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0;
        const double W0 = state.W0, H0 = state.H0;
        const Vec2   mlo = state.c - 0.4 * Vec2(W0, H0), mhi = state.c + 0.4 * Vec2(W0, H0);
        auto        &walls = sim.walls();
        for (int k = 0; k < 2; ++k)
          {
            walls[k].servo        = true;
            walls[k].velocity     = Vec2::Zero();
            walls[k].target_force = creep_stress_ * W0;
            walls[k].max_speed    = 1e-4 * specimen_.genesis.rmin / sim.time_step();
          }
        dem::CreepStepper stepper(creep_.stepper);
        bool              converged = true;
        stepper.equilibrate(sim, converged);
        const double        t0 = sim.time();
        CsvWriter           csv(ctx.output_dir / "creep.csv",
                      {"time_s",
                                 "creep_step_s",
                                 "axial_strain_platens",
                                 "axial_strain",
                                 "lateral_strain",
                                 "volumetric_strain",
                                 "axial_stress_MPa",
                                 "cracks_tension",
                                 "cracks_shear",
                                 "explicit_steps",
                                 "unbalanced_ratio"},
                      ctx.comm);
        std::vector<double> t_log, e_ax, e_vol, cracks;
        double              e_ax0 = 0, rupture = -1, deviation = 0;
        auto                record = [&](double t, double dt, double ratio) {
          const double H      = walls[1].p0.y() - walls[0].p0.y();
          const double eps_pl = (H0 - H) / H0;
          const double F = 0.5 * (walls[0].normal_force() + walls[1].normal_force());
          const Vec2   e = affine_strain(ctx, sim, state, mlo, mhi);
          const auto  &d = sim.diagnostics();
          deviation      = std::max(deviation, std::abs(F / W0 / creep_stress_ - 1));
          csv.row({t,
                   dt,
                   eps_pl,
                   -e.y(),
                   -e.x(),
                   -e.x() - e.y(),
                   F / W0 / 1e6,
                   double(d.cracks_tension),
                   double(d.cracks_shear),
                   double(stepper.state().explicit_steps),
                   ratio});
          if (t > 0)
            {
              t_log.push_back(t);
              e_ax.push_back(-e.y());
              e_vol.push_back(-e.x() - e.y());
              cracks.push_back(double(d.cracks_tension + d.cracks_shear));
            }
          else
            e_ax0 = -e.y();
          return eps_pl;
        };
        record(0.0, 0.0, sim.diagnostics().unbalanced_ratio);
        const long cracks0    = sim.diagnostics().cracks_tension + sim.diagnostics().cracks_shear;
        const bool corrode    = sim.bonds_corrode();
        const long corroding0 = corrode ? sim.corroding_bonds() : 0;
        if (corrode)
          ctx.pcout << "lab: stress corrosion: " << corroding0 << " of " << sim.diagnostics().bonds
                    << " bonds above the activation stress" << std::endl;
        ctx.pcout << "lab: creep at " << creep_stress_ / 1e6 << " MPa for " << creep_.duration
                  << " s, axial strain " << e_ax0 << " at its start" << std::endl;
        const auto start = std::chrono::steady_clock::now();
        auto       last  = start;
        while (sim.time() - t0 < creep_.duration)
          {
            const dem::CreepStepReport r = stepper.step(sim, creep_.duration - (sim.time() - t0));
            converged                    = converged && r.converged;
            const double eps_pl          = record(sim.time() - t0, r.step, r.ratio);
            const auto   now             = std::chrono::steady_clock::now();
            const bool   done            = !(sim.time() - t0 < creep_.duration);
            if (eps_pl > max_strain_)
              rupture = sim.time() - t0;
            if (std::chrono::duration<double>(now - last).count() >= dem_.progress_interval_s ||
                done || rupture >= 0)
              {
                const double frac = std::log1p(sim.time() - t0) / std::log1p(creep_.duration);
                ctx.pcout << "  " << dem::progress_line(r) << ", axial strain " << e_ax.back()
                          << ", " << std::lround(100 * frac) << " % of log time" << std::endl;
                last = now;
              }
            if (rupture >= 0)
              break;
            // The hold writes no checkpoint of its own: on SIGTERM/SIGINT it stops, and
            // --resume continues from the loading's last checkpoint and runs the hold again.
            if (ctx.checkpoint)
              {
                ctx.checkpoint->due(sim);
                if (ctx.checkpoint->stop_requested())
                  throw Interrupted("stopped by a signal in the creep hold at t = " +
                                    std::to_string(sim.time() - t0) +
                                    " s; the hold writes no checkpoint of its own: --resume "
                                    "continues from the last one before it, if any");
              }
          }
        const auto &d = sim.diagnostics();
        summary.set("creep_stress_MPa", creep_stress_ / 1e6);
        summary.set("creep_duration_s", sim.time() - t0);
        summary.set("creep_axial_strain_start", e_ax0);
        summary.set("creep_axial_strain_end", e_ax.empty() ? e_ax0 : e_ax.back());
        summary.set("creep_strain_ratio", e_ax.empty() || e_ax0 == 0 ? 1.0 : e_ax.back() / e_ax0);
        summary.set("creep_stress_max_deviation", deviation);
        summary.set("creep_cracks", d.cracks_tension + d.cracks_shear - cracks0);
        summary.set("creep_rupture_time_s", rupture);
        if (corrode)
          {
            // Bonds above the activation stress at the start and at the end of the hold.
            summary.set("creep_corroding_bonds_start", corroding0);
            summary.set("creep_corroding_bonds_end", sim.corroding_bonds());
          }
        creep_summary(summary, stepper.state(), converged, start);
        if (rupture >= 0)
          ctx.pcout << "lab: creep rupture after " << rupture << " s (platen strain above "
                    << max_strain_ << ")" << std::endl;
        if (root)
          {
            std::ostringstream title;
            title.precision(3);
            title << "creep at " << creep_stress_ / 1e6 << " MPa: strain against time";
            write_creep_plot(ctx.output_dir / "creep.svg",
                             title.str(),
                             "time (s)",
                             "strain (-)",
                             t_log,
                             {{"axial", e_ax}, {"volumetric", e_vol}});
            write_creep_plot(ctx.output_dir / "creep_cracks.svg",
                             "creep: cracks against time",
                             "time (s)",
                             "cracks",
                             t_log,
                             {{"cracks", cracks}});
          }
      }

      /// Phase 5: the moduli, strengths and cracks in the summary; cracks.csv, balls.csv and
      /// the stress-strain and crack-map plots.
      void
      report(const RunContext &ctx,
             dem::Simulation  &sim,
             const LabState   &state,
             Summary          &summary) const
      {
        const bool  root    = dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0;
        const bool  biaxial = type_ == "biaxial";
        const auto &s_ax = state.s_ax, &e_ax = state.e_ax, &e_lat = state.e_lat, &e_pl = state.e_pl,
                   &cracks_n         = state.cracks_n;
        const double      peak       = state.peak;
        const std::size_t peak_index = state.peak_index;
        // Moduli from the pre-peak stretch between 10 % and 50 % of the peak: from the balls'
        // affine strains (the material), and from the walls (PFC's measure: platen
        // displacement, side walls in the biaxial test; includes the seating of the rough
        // faces on the walls).
        std::vector<double> xs, ys, ls, xs_pl, ls_w;
        for (std::size_t k = 0; k <= peak_index; ++k)
          if (s_ax[k] >= 0.1 * peak && s_ax[k] <= 0.5 * peak)
            {
              xs.push_back(e_ax[k]);
              ys.push_back(s_ax[k]);
              ls.push_back(e_lat[k]);
              xs_pl.push_back(e_pl[k]);
              if (biaxial)
                ls_w.push_back(state.e_lat_walls[k]);
            }
        const double E    = xs.size() >= 2 ? slope(xs, ys) : 0.0;
        const double nu   = xs.size() >= 2 ? -slope(xs, ls) : 0.0;
        const double E_pl = xs.size() >= 2 ? slope(xs_pl, ys) : 0.0;
        // Crack initiation: the stress when the cracks first exceed 1 % of those at the peak.
        double sigma_ci = 0;
        for (std::size_t k = 0; k <= peak_index; ++k)
          if (cracks_n[k] > 0.01 * cracks_n[peak_index])
            {
              sigma_ci = s_ax[k];
              break;
            }
        // Crack damage and crack initiation from the volumetric (areal) strain, the standard
        // readings of the compression tests (cases/scenes/lab_readings.h: eps_v,elastic =
        // (1 - nu) sigma / E with the 2D moduli above; the biaxial test's constant confinement
        // drops out with the reference level). Not for the Brazilian disc or the creep test.
        const bool               compression = type_ == "uniaxial" || type_ == "biaxial";
        const VolumetricReadings vol         = compression ?
                                                 volumetric_readings(s_ax, e_ax, e_lat, peak_index, E, nu) :
                                                 VolumetricReadings();
        const auto               cracks      = sim.gather_cracks();
        const auto              &d           = sim.diagnostics();
        summary.set("test", type_);
        summary.set("balls", sim.total_balls());
        summary.set("bonds_installed", state.n_bonds);
        if (bonds_.strengths.grains.on())
          summary.set("bonds_inside_grains", sim.bonds_inside_grains());
        summary.set("bond_type", bond_type_name(bonds_.type));
        summary.set("porosity", state.porosity);
        summary.set("specimen_porosity", state.specimen_porosity);
        summary.set("interior_porosity", state.interior_porosity);
        summary.set("genesis",
                    specimen_.load_from.empty() ? specimen_.container : std::string("loaded"));
        if (!std::isnan(state.genesis_stress))
          summary.set("genesis_mean_stress_MPa", state.genesis_stress / 1e6);
        summary.set("time_step_s", sim.time_step());
        summary.set("peak_stress_MPa", peak / 1e6);
        if (type_ == "uniaxial")
          summary.set("ucs_MPa", peak / 1e6);
        if (type_ == "brazilian")
          summary.set("tensile_strength_MPa", peak / 1e6);
        summary.set("peak_force_N", state.peak_force);
        summary.set("youngs_modulus_GPa", E / 1e9);
        summary.set("poisson_ratio", nu);
        summary.set("youngs_modulus_platens_GPa", E_pl / 1e9);
        // The same material read as a plane-strain continuum (the far field's constants).
        const dem::Moduli ps = dem::plane_strain_moduli({E, nu});
        summary.set("youngs_modulus_plane_strain_GPa", ps.youngs_modulus / 1e9);
        summary.set("poisson_ratio_plane_strain", ps.poisson_ratio);
        if (biaxial)
          summary.set("poisson_ratio_walls", xs.size() >= 2 ? -slope(xs_pl, ls_w) : 0.0);
        summary.set("crack_initiation_stress_MPa", sigma_ci / 1e6);
        if (compression)
          {
            summary.set("crack_initiation_volumetric_MPa", vol.crack_initiation_stress / 1e6);
            summary.set("crack_damage_stress_MPa", vol.crack_damage_stress / 1e6);
            summary.set("volumetric_reversal_before_peak", vol.reversed);
            summary.set("crack_volumetric_threshold", vol.threshold);
            summary.set("crack_volumetric_noise", vol.noise);
          }
        summary.set("cracks_tension", d.cracks_tension);
        summary.set("cracks_shear", d.cracks_shear);
        summary.set("cracks_at_peak", cracks_n[peak_index]);
        summary.set("steps", static_cast<long>(sim.step()));
        ctx.pcout << "lab: peak " << peak / 1e6 << " MPa, E " << E / 1e9 << " GPa, nu " << nu
                  << ", cracks " << d.cracks_tension << " tension + " << d.cracks_shear << " shear"
                  << std::endl;
        if (compression)
          ctx.pcout << "lab: crack initiation " << sigma_ci / 1e6 << " MPa (crack count), "
                    << vol.crack_initiation_stress / 1e6
                    << " MPa (volumetric strain), crack damage " << vol.crack_damage_stress / 1e6
                    << " MPa" << (vol.reversed ? "" : " (no reversal before the peak)")
                    << std::endl;
        if (root)
          {
            write_cracks_csv(ctx.output_dir / "cracks.csv", cracks);
            write_balls_csv(ctx.output_dir / "balls.csv", sim.gather_balls());
            std::vector<double> s_mpa;
            for (const double s : s_ax)
              s_mpa.push_back(s / 1e6);
            std::vector<PlotSeries> curves = {{"axial (balls)", e_ax, s_mpa},
                                              {"axial (platens)", e_pl, s_mpa, false, true},
                                              {"lateral (balls)", e_lat, s_mpa}};
            if (compression && vol.volumetric.size() == s_ax.size())
              {
                curves.push_back({"volumetric (balls)", vol.volumetric, s_mpa});
                if (!vol.crack_volumetric.empty())
                  curves.push_back({"crack volumetric", vol.crack_volumetric, s_mpa, false, true});
                // volumetric.csv: the readings' curves per record.
                std::ofstream f(ctx.output_dir / "volumetric.csv");
                f << "axial_stress_MPa,axial_strain,lateral_strain,volumetric_strain,"
                     "crack_volumetric_strain\n";
                f.precision(10);
                for (std::size_t k = 0; k < s_ax.size(); ++k)
                  f << s_mpa[k] << ',' << e_ax[k] << ',' << e_lat[k] << ',' << vol.volumetric[k]
                    << ',' << (vol.crack_volumetric.empty() ? NAN : vol.crack_volumetric[k])
                    << '\n';
                check_written(f, ctx.output_dir / "volumetric.csv");
              }
            write_svg_plot(ctx.output_dir / "stress_strain.svg",
                           {type_ + " test: stress against strain", "strain (-)", "stress (MPa)"},
                           curves);
            write_crack_map(ctx.output_dir / "crack_map.svg",
                            type_ + " test: cracks at the end (" + std::to_string(cracks.size()) +
                              ")",
                            sim.gather_balls(),
                            cracks,
                            state.lo,
                            state.hi);
          }
        else
          {
            sim.gather_balls();
            sim.gather_balls();
          }
      }

      /// A periodic cell, tiled over the specimen rectangle [0, W] x [0, H]; the balls wholly
      /// inside are kept (ids renumbered 0..n-1 in tiling order) and the box is the rectangle.
      dem::Specimen
      periodic_specimen(const RunContext                                                 &ctx,
                        const std::function<void(const dem::Simulation &, const char *)> &report,
                        const dem::GenesisCheckpoints *hooks) const
      {
        const double            cell_size = specimen_.cell_size;
        dem::SpecimenParameters cp        = specimen_.genesis;
        cp.width = cp.height = cell_size > 0 ? cell_size : specimen_.genesis.width;
        if (cell_size > 0)
          cp.width_parameter = cp.height_parameter = "Specimen/cell size";
        const dem::Specimen cell =
          dem::make_periodic_specimen(ctx.comm, cp, dem_.sim, dem_.genesis_law, report, hooks);
        ctx.pcout << "lab: periodic cell " << cp.width << " m, " << cell.balls.size()
                  << " balls, porosity " << cell.porosity << ", mean stress "
                  << cell.mean_stress / 1e6 << " MPa" << std::endl;
        dem::Specimen out;
        out.lo = Vec2(0, 0);
        out.hi = Vec2(specimen_.genesis.width, specimen_.genesis.height);
        for (auto &b : dem::tile_specimen(cell, out.lo, out.hi, {}))
          if (b.x.x() - b.radius >= out.lo.x() && b.x.x() + b.radius <= out.hi.x() &&
              b.x.y() - b.radius >= out.lo.y() && b.x.y() + b.radius <= out.hi.y())
            {
              b.id = static_cast<dem::BallId>(out.balls.size());
              out.balls.push_back(b);
            }
        out.floaters_removed = cell.floaters_removed;
        out.floaters_grown   = cell.floaters_grown;
        out.steps            = cell.steps;
        out.porosity         = cell.porosity; // of the packing; the cut adds the surface voids
        out.mean_stress      = cell.mean_stress;
        return out;
      }

      DemConfig        dem_;
      SpecimenSettings specimen_;
      BondSettings     bonds_;
      std::string      type_;
      double           speed_ = 0, confine_ = 0, post_peak_ = 0, max_strain_ = 0;
      double           creep_stress_ = 0;
      CreepSettings    creep_;
      unsigned int     every_ = 500;
    };
  } // namespace

  namespace
  {
    const SceneRegistration
      registration("lab",
                   "bonded specimen: genesis and uniaxial, biaxial or Brazilian test",
                   make_scene<LabScene>);
  } // namespace
} // namespace cairn
