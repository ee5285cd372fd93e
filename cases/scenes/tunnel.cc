// The coupled tunnel (seed: Wang et al. 2009, section 5): a bonded-particle zone around a
// circular tunnel, tied through an overlap band to a deal.II elastic far field
// (coupling/README.md), brought to the in-situ stress, then excavated in stages (the support the
// removed balls gave is released like FLAC's relax), each stage run to equilibrium, cracks
// recorded throughout. Also the coupling tests: with `Tunnel/excavate = false` the patch test
// (uniform in-situ stress, no hole), with unbreakable bonds the elastic tunnel against Kirsch.
// The procedure's pieces are in coupling/; this driver runs them in order (its parameters,
// geometry and packing: tunnel_setup.cc; the analyses of the end state and the report:
// tunnel_report.cc).
//
// Sign conventions of the outputs: compression positive, u_r positive outward.
#include "cases/scenes/tunnel.h"

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <optional>
#include <string>

#include "cases/driver/checkpoint.h"
#include "cases/driver/creep_report.h"
#include "cases/driver/output.h"
#include "coupling/creep_hold.h"
#include "dem/error.h"

namespace cairn::tunnel
{
  namespace
  {
    using dem::Vec2;

    /// creep.csv's rows (rank 0; a resumed hold's file is whole).
    std::vector<std::vector<double>>
    read_creep_csv(const std::filesystem::path &dir)
    {
      std::ifstream                    in(dir / "creep.csv");
      std::string                      line;
      std::vector<std::vector<double>> rows;
      std::getline(in, line); // the header
      while (std::getline(in, line))
        {
          std::vector<double> v;
          std::size_t         pos = 0;
          while (pos <= line.size())
            {
              const std::size_t next = std::min(line.find(',', pos), line.size());
              v.push_back(std::stod(line.substr(pos, next - pos)));
              pos = next + 1;
            }
          rows.push_back(std::move(v));
        }
      return rows;
    }

    /// creep.svg: the wall's convergence at crown and side wall against log time in the
    /// hold, from creep.csv's rows.
    void
    plot_creep(const std::filesystem::path &dir, const std::vector<std::vector<double>> &rows)
    {
      std::vector<double> t, crown, wall;
      for (const auto &v : rows)
        if (v.size() >= 5 && v[0] > 0)
          {
            t.push_back(v[1]);
            crown.push_back(v[3] * 1e3);
            wall.push_back(v[4] * 1e3);
          }
      write_creep_plot(dir / "creep.svg",
                       "tunnel creep hold: wall convergence against time",
                       "time after the last stage (days)",
                       "convergence (mm)",
                       t,
                       {{"side wall", wall}, {"crown", crown}});
    }

    /// The largest decrease of the released supports' work from one row of creep.csv to the
    /// next, over its value at the start (column 8, support_work_J); 0 when it never decreases.
    double
    largest_work_decrease(const std::vector<std::vector<double>> &rows)
    {
      double drop = 0;
      for (std::size_t k = 1; k < rows.size(); ++k)
        if (rows[k].size() > 8 && rows[0].size() > 8 && rows[0][8] > 0)
          drop = std::max(drop, (rows[k - 1][8] - rows[k][8]) / rows[0][8]);
      return drop;
    }

    /// One run of the procedure: its phases in the order run() calls them.
    class Procedure
    {
    public:
      Procedure(const RunContext &ctx, const Parameters &prm)
        : ctx_(ctx)
        , prm_(prm)
        , checkpoint_(ctx.checkpoint)
        , resuming_(checkpoint_ && checkpoint_->resuming_main())
        , resuming_setup_(checkpoint_ && checkpoint_->resuming() &&
                          checkpoint_->resumed_phase() == setup_phase)
        , root_(dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
        , progress_(ctx.comm, prm.dem.progress_interval_s)
        , g_(make_geometry(prm, ctx.pcout))
        , sim_(ctx.comm, zone_domain(prm, g_), prm.dem.sim, prm.dem.ball_law, prm.dem.wall_law)
        , vtk_(ctx.output_dir, ctx.comm)
        , bond_vtk_(ctx.output_dir, ctx.comm)
      {}

      void
      run(Summary &summary)
      {
        make_zone();
        install_in_situ();
        tie_far_fields();
        relax_in_situ();
        report().in_situ(summary);
        in_situ_snapshots();
        if (!prm_.excavate)
          {
            summary.set("steps", static_cast<long>(state_.total_steps));
            return;
          }
        excavate();
        run_stages();
        hold(summary);
        analyse(summary);
      }

    private:
      /// The checkpoints' phase from the zone's making to the end of the coupled in-situ
      /// relaxation (the scene bytes: a SetupPoint).
      static constexpr const char *setup_phase = "in-situ";

      void
      make_zone();
      void
      install_in_situ();
      void
      install_bonds_in_situ();
      void
      tie_far_fields();
      void
      relax_in_situ();
      void
      in_situ_snapshots();
      void
      excavate();
      void
      run_stages();
      void
      hold(Summary &summary);
      /// The creep hold's checkpoint bytes (the stage history complete, creep.csv's length).
      void
      write_hold_state(dem::ByteWriter &w);
      /// The analyses of the final state and the report of the results.
      void
      analyse(Summary &summary)
      {
        const Report r = report();
        r.results(r.analyse(), summary);
      }
      Report
      report()
      {
        return {ctx_, prm_, g_, state_, sim_, *cpl_, *far_, resuming_};
      }
      /// A safe point of the in-situ set-up: a checkpoint of the phase "in-situ" if one is due
      /// (throws Interrupted after a signal). `point` fills in where the set-up is.
      void
      setup_safe_point(const std::function<void(SetupPoint &)> &point)
      {
        checkpoint_->safe_point(sim_, [&](dem::ByteWriter &w) {
          SetupPoint s;
          point(s);
          s.total_steps   = state_.total_steps;
          s.n_bonds       = state_.n_bonds;
          s.porosity      = state_.porosity;
          s.sigma_genesis = sigma_genesis_;
          s.in_situ       = state_.in_situ;
          s.fields([&](const auto &v) { w.put(v); });
        });
      }

      const RunContext   &ctx_;
      const Parameters   &prm_;
      Checkpointer *const checkpoint_; ///< null: no checkpoints
      /// resuming_: a checkpoint of the stages (phase ""); resuming_setup_: of the in-situ
      /// set-up, whose point is setup_.
      const bool                               resuming_, resuming_setup_, root_;
      SetupPoint                               setup_;
      Progress                                 progress_;
      const Geometry                           g_;
      State                                    state_;
      dem::Simulation                          sim_;
      std::optional<coupling::OverlapCoupling> cpl_;
      std::optional<coupling::CoupledZone>     zone_;
      std::optional<coupling::FarFields>       far_;
      BallVtkSeries                            vtk_;
      BondVtkSeries                            bond_vtk_;
      Mat2                                     sigma_genesis_;
    };

    /// The particle zone (fresh, with its bonds unless they come at the in-situ stress, or
    /// the checkpoint's), its overlap coupling and its relaxation.
    void
    Procedure::make_zone()
    {
      const Parameters &p = prm_;
      if (resuming_)
        checkpoint_->restore(sim_);
      else if (resuming_setup_)
        {
          dem::ByteReader saved = checkpoint_->scene_state();
          setup_.fields([&](auto &v) { saved.get(v); });
          checkpoint_->restore(sim_);
          state_.porosity = setup_.porosity;
          state_.n_bonds  = setup_.n_bonds;
        }
      else
        {
          const Packing packing = make_packing(ctx_, p, g_, progress_);
          if (checkpoint_)
            checkpoint_->begin_phase(setup_phase); // the zone's simulation from here
          state_.porosity = packing.porosity;
          for (const auto &b : packing.balls)
            sim_.add_ball(b);
          sim_.setup();
          state_.n_bonds = p.bonds_in_situ ? 0 : install_bonds(sim_, p.bonds);
        }
      const auto [kn, ks] = pair_stiffness(p, g_.rmean);
      cpl_.emplace(sim_, overlap_parameters(p, g_, kn, resuming_ || resuming_setup_));
      zone_.emplace(coupling::CoupledZone{
        sim_, *cpl_, relax_control(p, g_), [this](const coupling::RelaxResult &) {
          progress_.update(sim_, -1);
        }});
      ctx_.pcout << "tunnel: " << sim_.total_balls() << " balls (" << cpl_->band_balls()
                 << " in the band), "
                 << (p.bonds_in_situ ? "bonds at the in-situ stress" :
                                       std::to_string(state_.n_bonds) + " bonds")
                 << ", porosity " << state_.porosity << ", dt = " << sim_.time_step() << " s"
                 << std::endl;
      if (resuming_setup_)
        {
          sigma_genesis_     = setup_.sigma_genesis;
          state_.in_situ     = setup_.in_situ;
          state_.total_steps = setup_.total_steps;
          cpl_->set_reference_strain(state_.in_situ.eps);
          ctx_.pcout << "tunnel: resuming the in-situ set-up at step " << sim_.step() << " ("
                     << (setup_.where == SetupPoint::Where::installation ?
                           "installation " + std::to_string(setup_.installation.iteration) :
                           std::string("the coupled relaxation"))
                     << ")" << std::endl;
          return;
        }
      sigma_genesis_       = coupling::ring_stress(sim_, g_.r_meas);
      state_.in_situ.lame  = coupling::Lame::hexagonal_lattice(kn, ks); // the first guess
      state_.in_situ.sigma = sigma_genesis_;
    }

    /// The in-situ state through the band (no far field yet), or the checkpoint's state.
    void
    Procedure::install_in_situ()
    {
      if (resuming_)
        {
          dem::ByteReader saved = checkpoint_->scene_state();
          state_.read(saved);
          cpl_->set_reference_strain(state_.in_situ.eps);
          if (state_.hold.running)
            ctx_.pcout << "tunnel: resuming the creep hold at t = " << sim_.time() - state_.hold.t0
                       << " s at step " << sim_.step() << std::endl;
          else if (state_.stage_running > 0)
            ctx_.pcout << "tunnel: resuming stage " << state_.stage_running << " at step "
                       << sim_.step() << " (" << state_.relax_state.result.steps
                       << " steps of the stage done)" << std::endl;
          else
            ctx_.pcout << "tunnel: resuming after stage " << state_.stage0 << " at step "
                       << sim_.step() << std::endl;
          return;
        }
      if (resuming_setup_ && setup_.where == SetupPoint::Where::coupled)
        return; // installed (and bonded) before the checkpoint
      std::optional<InstallationLog> log;
      if (resuming_setup_)
        log.emplace(ctx_, setup_.installation_bytes);
      else
        log.emplace(ctx_);
      // Safe points at the exchanges of the installation's relaxations.
      coupling::InSituCheckpoints checkpoints;
      if (checkpoint_)
        checkpoints.at_exchange = [&](const coupling::InSituPoint &at) {
          setup_safe_point([&](SetupPoint &s) {
            s.where              = SetupPoint::Where::installation;
            s.installation       = at;
            s.installation_bytes = log->bytes();
          });
        };
      if (resuming_setup_)
        checkpoints.start = &setup_.installation;
      coupling::install_in_situ(*zone_,
                                {g_.sigma0, g_.r_meas, prm_.installation_tolerance},
                                sigma_genesis_,
                                state_.in_situ,
                                std::ref(*log),
                                checkpoints);
      if (prm_.bonds_in_situ)
        install_bonds_in_situ();
      state_.total_steps += state_.in_situ.steps;
    }

    void
    Procedure::install_bonds_in_situ()
    {
      // Bonds at the in-situ state (zero force), then the bonded zone's constants from a probe.
      const BondSettings &bonds     = prm_.bonds;
      state_.n_bonds                = install_bonds(sim_, bonds);
      const coupling::Lame unbonded = state_.in_situ.lame;
      const auto           probe    = coupling::probe_constants(*zone_, g_.r_meas, state_.in_situ);
      ctx_.pcout << "tunnel: " << state_.n_bonds << " bonds installed at the in-situ stress; "
                 << "bonded zone: lambda " << probe.lame.lambda / 1e9 << " GPa, mu "
                 << probe.lame.mu / 1e9 << " GPa (unbonded " << unbonded.lambda / 1e9 << ", "
                 << unbonded.mu / 1e9 << "), probe " << probe.steps << " steps" << std::endl;
    }

    /// The far fields with the measured constants, the tied one connected to the band; the
    /// first exchange of a fresh run.
    void
    Procedure::tie_far_fields()
    {
      const Parameters &p = prm_;
      far_.emplace(ctx_.comm,
                   p.far_field,
                   coupling::FarFieldSetting{
                     p.radius, g_.r_in, g_.r_out, p.band_width, p.sigma1, p.sigma3, p.sigma1_angle},
                   state_.in_situ.lame);
      far_->tie(*cpl_);
      if (!resuming_)
        {
          // Resuming the coupled relaxation, this exchange gives the checkpoint's anchors
          // again (they are a function of the balls' positions) and the far field's solution.
          const double ch = cpl_->exchange();
          if (!(resuming_setup_ && setup_.where == SetupPoint::Where::coupled))
            ctx_.pcout << "tunnel: far field tied: first anchor change " << ch
                       << " m, largest far-field displacement in the band "
                       << cpl_->max_far_field_displacement() << " m" << std::endl;
        }
      far_->build_coarse();
    }

    /// The coupled in-situ equilibrium and its measures (a resumed run has them).
    void
    Procedure::relax_in_situ()
    {
      if (resuming_)
        return;
      // Safe points at its exchanges.
      coupling::RelaxControl control = zone_->control;
      if (checkpoint_)
        control.at_exchange = [&](const coupling::RelaxState &at) {
          setup_safe_point([&](SetupPoint &s) {
            s.where   = SetupPoint::Where::coupled;
            s.coupled = at;
          });
        };
      if (resuming_setup_ && setup_.where == SetupPoint::Where::coupled)
        control.start = &setup_.coupled;
      const auto r =
        cpl_->relax(control, zone_->progress, prm_.coarse_every > 0 ? &far_->coarse() : nullptr);
      state_.total_steps += r.steps;
      ctx_.pcout << "tunnel: coupled in-situ equilibrium after " << r.steps << " steps ("
                 << r.exchanges << " exchanges), ratio " << r.ratio << ", anchor change "
                 << r.anchor_change << " m" << std::endl;
      InSituMeasures &m    = state_.measures;
      state_.in_situ.sigma = coupling::ring_stress(sim_, g_.r_meas);
      m.band               = far_->band_stress(g_.sigma0);
      m.ring_error         = coupling::worst_ring_error(sim_, g_.sigma0, g_.r_meas, 3);
      const auto ties      = cpl_->tie_forces();
      m.tie_sum            = ties.sum;
      m.tie_magnitude      = ties.magnitude;
      m.tie_balls          = ties.balls;
      m.zone_error         = coupling::relative_error(state_.in_situ.sigma, g_.sigma0);
      m.cracks             = sim_.diagnostics().cracks_tension + sim_.diagnostics().cracks_shear;
      if (prm_.hold && prm_.settle_in_situ)
        {
          // In equilibrium at the in-situ stress: the contacts at rest at their forces.
          sim_.settle_viscous_units();
          ctx_.pcout << "tunnel: the viscoelastic contacts"
                     << (sim_.bonds_creep() ? " and flat-joint elements" : "")
                     << " at rest at the in-situ stress (Creep/settle in-situ)" << std::endl;
        }
    }

    /// The balls, bonds and far field at the in-situ state (a resumed run: the snapshots so far).
    void
    Procedure::in_situ_snapshots()
    {
      if (resuming_)
        return vtk_.restore_entries(
          state_.vtk_entries); // bonds.pvd, far_field.pvd: the resumed part
      vtk_.write(sim_);
      bond_vtk_.write(sim_);
      if (far_->tied())
        far_->tied()->output_results(ctx_.output_dir.string(), 0, 0.);
    }

    /// The balls inside r = a go; their forces on the rest become the supports (a resumed run
    /// has them and rebuilds the wall balls' positions); the predictor of the stages.
    void
    Procedure::excavate()
    {
      const double a = prm_.radius, rmax = prm_.specimen.genesis.rmax;
      if (!resuming_)
        {
          state_.opening = coupling::excavate(sim_, a, 3 * rmax, 4 * rmax);
          for (const auto &[id, X] : state_.opening.wall)
            {
              state_.wall_ids.push_back(id);
              state_.wall_x.push_back(X);
            }
        }
      else if (root_)
        for (std::size_t k = 0; k < state_.wall_ids.size(); ++k)
          state_.opening.wall[state_.wall_ids[k]] = state_.wall_x[k];
      ctx_.pcout << "tunnel: excavation: " << state_.opening.removed
                 << " balls removed, supports on " << state_.opening.supports.ids.size()
                 << " balls; "
                 << (prm_.release_at_once ?
                       std::string("released all at once: one step, no predictor "
                                   "(Tunnel/release = at once)") :
                       "released in " + std::to_string(prm_.stages) + " equal stages")
                 << std::endl;
      far_->build_predictor();
    }

    /// The excavation's stages after the set-up (or after the checkpoint a resumed run starts
    /// from), with their checkpoints and outputs.
    void
    Procedure::run_stages()
    {
      CsvWriter  history     = report().stage_history();
      const auto scene_bytes = [&](dem::ByteWriter &w) {
        state_.write(w, history.bytes(), vtk_.entries());
      };
      // A checkpoint at the end of the set-up (stage 0) and of every stage, and inside a stage
      // at the exchanges where one is due (after a SIGTERM/SIGINT that is the next exchange,
      // and the run stops there).
      const auto stage_checkpoint = [&](unsigned int k) {
        if (!checkpoint_)
          return;
        checkpoint_->due(sim_); // installs the signal handlers, notes a signal
        state_.stages_done   = k;
        state_.stage_running = 0;
        checkpoint_->write(sim_, scene_bytes);
        if (checkpoint_->stop_requested())
          throw Interrupted("stopped by a signal at step " + std::to_string(sim_.step()) +
                            " after writing " + checkpoint_->latest().string() +
                            "; continue with --resume " + ctx_.output_dir.string());
      };
      if (!resuming_)
        {
          if (checkpoint_)
            checkpoint_->begin_phase(""); // the stages from here
          stage_checkpoint(0);
        }
      coupling::StageHooks hooks;
      if (checkpoint_)
        hooks.at_exchange = [&](unsigned int k, const coupling::RelaxState &s) {
          state_.stages_done   = k - 1;
          state_.stage_running = k;
          state_.relax_state   = s;
          checkpoint_->safe_point(sim_, scene_bytes); // throws Interrupted after a signal
        };
      hooks.after_stage = [&](unsigned int k, double lambda, const coupling::RelaxResult &r) {
        state_.total_steps += r.steps;
        state_.stages_not_converged += !r.converged;
        state_.last_stage_converged = r.converged;
        report().stage(history, k, lambda, r, vtk_, bond_vtk_);
        stage_checkpoint(k);
      };
      if (!resuming_) // the energy accounts at the excavation's start, for either release
        {
          const auto &d     = sim_.diagnostics();
          state_.energy0[0] = d.damping_work;
          state_.energy0[1] = d.slip_work;
          state_.energy0[2] = d.viscous_work;
          state_.energy0[3] = d.bond_break_energy;
        }
      if (prm_.release_at_once)
        {
          hooks.in_dynamic_phase = [&](const coupling::RelaxState &s) {
            const auto &d               = sim_.diagnostics();
            state_.dynamic_peak_kinetic = std::max(state_.dynamic_peak_kinetic, d.kinetic_energy);
            if (s.result.steps < prm_.dynamic_steps)
              return;
            Results z;
            const auto [uc, us]       = report().convergence(z);
            state_.dynamic_end_rf     = z.rf / prm_.radius;
            state_.dynamic_end_steps  = s.result.steps;
            state_.dynamic_end_cracks = d.cracks_tension + d.cracks_shear;
            state_.dynamic_end_uc     = uc;
            state_.dynamic_end_us     = us;
            ctx_.pcout << "tunnel: the release all at once: " << s.result.steps
                       << " dynamic steps, cracks " << d.cracks_tension << " tension + "
                       << d.cracks_shear << " shear, convergence crown " << uc * 1e3
                       << " mm, side wall " << us * 1e3 << " mm, r_f/a " << state_.dynamic_end_rf
                       << ", ratio " << s.result.ratio << ", largest kinetic energy "
                       << state_.dynamic_peak_kinetic
                       << " J; relaxation with coarse corrections from here" << std::endl;
          };
        }
      coupling::StageControl control{prm_.stages,
                                     prm_.min_stage_steps,
                                     prm_.quiet_steps,
                                     prm_.coarse_every > 0};
      control.at_once              = prm_.release_at_once;
      control.dynamic_steps        = prm_.dynamic_steps;
      control.at_once_coarse_every = prm_.release_coarse_every;
      coupling::run_stages(*zone_,
                           state_.opening.supports,
                           far_->predictor(),
                           control,
                           {state_.stage0, state_.stage_running, state_.relax_state},
                           hooks);
      state_.stages_bytes = history.bytes(); // complete: the hold's checkpoints keep it
    }

    void
    Procedure::write_hold_state(dem::ByteWriter &w)
    {
      state_.stages_done   = prm_.stages;
      state_.stage_running = 0;
      state_.write(w, state_.stages_bytes, vtk_.entries());
    }

    /// The creep hold after the last stage (Creep/hold): coupling::run_creep_hold, and its
    /// outputs (creep.csv, the crack maps at its stops, creep.svg, the summary's hold keys).
    void
    Procedure::hold(Summary &summary)
    {
      if (!prm_.hold)
        return;
      const CreepSettings &c   = prm_.creep;
      const double         a   = prm_.radius;
      const Report         rep = report();
      // Something changes in time: viscous contacts, viscous flat joints (Bonds/viscous) or
      // bonds that corrode (stress corrosion, Bonds/corrosion beta1 > 0).
      const bool creeps =
        std::visit([](const auto &l) { return dem::creeps(l); }, prm_.dem.ball_law) ||
        sim_.bonds_creep() || sim_.bonds_corrode();
      const bool               resume_hold = resuming_ && state_.hold.running;
      std::optional<CsvWriter> csv;
      if (resume_hold)
        csv.emplace(ctx_.output_dir / "creep.csv", ctx_.comm, state_.creep_bytes);
      else
        csv.emplace(ctx_.output_dir / "creep.csv",
                    std::vector<std::string>{"time_s",
                                             "time_days",
                                             "creep_step_s",
                                             "convergence_crown_m",
                                             "convergence_sidewall_m",
                                             "cracks_tension",
                                             "cracks_shear",
                                             "rf_over_a",
                                             "support_work_J",
                                             "explicit_steps",
                                             "unbalanced_ratio"},
                    ctx_.comm);
      Results z;
      // The work of the released supports on the displacement since the excavation,
      // W = sum_k (-F_k) . (x_k - X_k) over the support balls (the excavation's load; rank 0,
      // z.all is gathered there): with contacts that only soften in the hold it can only grow
      // (docs/creep.md, the tunnel in time).
      const auto support_work = [&] {
        const coupling::Supports          &sp = state_.opening.supports;
        std::map<dem::BallId, std::size_t> slot;
        for (std::size_t k = 0; k < z.all.size(); ++k)
          slot[z.all[k].id] = k;
        double w = 0;
        for (std::size_t k = 0; k < sp.ids.size(); ++k)
          {
            const auto it = slot.find(sp.ids[k]);
            if (it != slot.end())
              w -= sp.force[k].dot(z.all[it->second].x - sp.x[k]);
          }
        MPI_Bcast(&w, 1, MPI_DOUBLE, 0, ctx_.comm);
        return w;
      };
      double     work     = 0;
      bool       measured = false; // z and work hold the present state (z.all: rank 0 only)
      const auto record   = [&](double t, double dt, double ratio) {
        measured            = true;
        const auto [uc, us] = rep.convergence(z);
        work                = support_work();
        const auto &d       = sim_.diagnostics();
        csv->row({t,
                  t / 86400,
                  dt,
                  uc,
                  us,
                  double(d.cracks_tension),
                  double(d.cracks_shear),
                  z.rf / a,
                  work,
                  double(state_.hold.creep.explicit_steps),
                  ratio});
        return std::make_pair(uc, us);
      };
      // A checkpoint at the start and at the end of every creep step where one is due (after
      // a SIGTERM/SIGINT the next one, and the run stops there).
      const auto hold_checkpoint = [&] {
        if (!checkpoint_)
          return;
        state_.creep_bytes = csv->bytes();
        checkpoint_->safe_point(sim_, [&](dem::ByteWriter &w) { write_hold_state(w); });
      };
      const auto map_name = [](double t) {
        char b[32];
        std::snprintf(b, sizeof b, "%gd", t / 86400);
        return std::string(b);
      };
      const auto start = std::chrono::steady_clock::now();
      auto       last  = start;
      double     uc = state_.hold_uc0, us = state_.hold_us0;

      coupling::CreepHoldHooks hooks;
      hooks.after_equilibrium = [&](const coupling::RelaxResult &r) {
        state_.total_steps += r.steps;
      };
      hooks.at_start = [&](const coupling::CreepHoldState &) {
        state_.hold_cracks0 = sim_.diagnostics().cracks_tension + sim_.diagnostics().cracks_shear;
        std::tie(uc, us)    = record(0.0, 0.0, sim_.diagnostics().unbalanced_ratio);
        state_.hold_uc0     = uc;
        state_.hold_us0     = us;
        state_.hold_w0      = work;
        ctx_.pcout << "tunnel: creep hold of " << c.duration << " s (" << c.duration / 86400
                   << " days): convergence crown " << uc * 1e3 << " mm, side wall " << us * 1e3
                   << " mm, r_f/a " << z.rf / a << " at its start" << std::endl;
        if (!creeps)
          ctx_.pcout << "tunnel: the contacts are linear and the bonds do not corrode: "
                        "nothing creeps; the hold is skipped (creep.csv holds its start)"
                     << std::endl;
        hold_checkpoint();
      };
      hooks.after_step = [&](double                      t,
                             const dem::CreepStepReport &r,
                             const std::vector<double>  &maps,
                             const coupling::CreepHoldState &) {
        std::tie(uc, us) = record(t, r.step, r.ratio);
        for (const double tm : maps)
          if (root_)
            {
              const std::string name = map_name(tm);
              rep.wall_crack_map(z, "crack_map_creep_" + name + ".svg", "t = " + name + ": ");
            }
        const auto now  = std::chrono::steady_clock::now();
        const bool done = !(t < c.duration);
        if (std::chrono::duration<double>(now - last).count() >= prm_.dem.progress_interval_s ||
            done)
          {
            ctx_.pcout << "  " << dem::progress_line(r) << ", " << std::max(0.0, c.duration - t)
                       << " s left (" << std::max(0.0, c.duration - t) / 86400
                       << " days); convergence crown " << uc * 1e3 << " mm, side wall " << us * 1e3
                       << " mm, r_f/a " << z.rf / a << std::endl;
            last = now;
          }
        hold_checkpoint(); // throws Interrupted after a signal
      };
      coupling::run_creep_hold(
        *zone_,
        far_->predictor(),
        {c.stepper, c.duration, prm_.map_times, prm_.quiet_steps, prm_.coarse_every > 0, creeps},
        state_.hold,
        hooks);

      const auto  &d  = sim_.diagnostics();
      const auto  &s  = state_.hold.creep;
      const double t0 = state_.hold.t0;
      if (!measured) // a resumed run whose hold had ended (or was skipped): its end
        {
          std::tie(uc, us) = rep.convergence(z);
          work             = support_work();
        }
      summary.set("creep_duration_s", creeps ? sim_.time() - t0 : 0.0);
      summary.set("creep_convergence_crown_m", uc);
      summary.set("creep_convergence_wall_m", us);
      summary.set("creep_convergence_crown_start_m", state_.hold_uc0);
      summary.set("creep_convergence_wall_start_m", state_.hold_us0);
      summary.set("creep_rf_over_a", z.rf / a);
      summary.set("creep_support_work_ratio", state_.hold_w0 > 0 ? work / state_.hold_w0 : 1.0);
      summary.set("creep_cracks", d.cracks_tension + d.cracks_shear - state_.hold_cracks0);
      creep_summary(summary, s, state_.hold.converged != 0, start);
      ctx_.pcout << "tunnel: creep hold: " << s.creep_steps << " creep steps, " << s.explicit_steps
                 << " explicit steps; convergence crown " << uc * 1e3 << " mm ("
                 << state_.hold_uc0 * 1e3 << " at the start), side wall " << us * 1e3 << " mm ("
                 << state_.hold_us0 * 1e3 << "), r_f/a " << z.rf / a << ", "
                 << d.cracks_tension + d.cracks_shear - state_.hold_cracks0 << " cracks in the hold"
                 << std::endl;
      // The supports' work grows monotonically in the hold (docs/creep.md): its largest
      // decrease between two records shows the equilibria's noise.
      double work_drop = 0;
      if (root_ && creeps)
        {
          const auto rows = read_creep_csv(ctx_.output_dir);
          plot_creep(ctx_.output_dir, rows);
          work_drop = largest_work_decrease(rows);
        }
      MPI_Bcast(&work_drop, 1, MPI_DOUBLE, 0, ctx_.comm);
      summary.set("creep_support_work_largest_decrease", work_drop);
    }

    class TunnelScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        Parameters::declare(prm);
      }
      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        prm_.parse(prm);
      }
      bool
      resumable() const override
      {
        return true;
      }
      /// The depth of failure's threshold is applied to the crack records at the end only.
      std::vector<std::string>
      reading_parameters() const override
      {
        return {"Tunnel/failure density"};
      }
      void
      run(const RunContext &ctx, Summary &summary) override
      {
        Procedure(ctx, prm_).run(summary);
      }

    private:
      Parameters prm_;
    };
  } // namespace
} // namespace cairn::tunnel

namespace cairn
{
  namespace
  {
    const SceneRegistration registration("tunnel",
                                         "coupled tunnel excavation: particle zone + far field",
                                         make_scene<tunnel::TunnelScene>);
  } // namespace
} // namespace cairn
