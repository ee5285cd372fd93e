// The coupled tunnel scene's data: its parameters, its geometry and the state a run carries
// from phase to phase (and saves with its checkpoints). The procedure's pieces are in coupling/.
#pragma once

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cases/driver/creep_parameters.h"
#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "coupling/analysis/wall_measures.h"
#include "coupling/creep_hold.h"
#include "coupling/excavation.h"
#include "coupling/far_fields.h"
#include "coupling/in_situ.h"
#include "dem/creep.h"
#include "dem/lab/genesis.h"
#include "dem/serialize.h"

namespace cairn::tunnel
{
  using coupling::Mat2;

  /// Every setting of the tunnel scene (Contact, Specimen, Bonds, Tunnel), parsed and checked.
  struct Parameters
  {
    DemConfig        dem;
    std::string      packing;               ///< random | lattice
    SpecimenSettings specimen;              ///< a periodic cell tiled over the zone
    BondSettings     bonds;                 ///< parallel bonds, contact bonds or flat joints
    bool             bonds_in_situ = false; ///< Bonds/install at = in-situ

    double radius = 0, sigma_c = 0, sigma_max_over_sigma_c = 0, stress_ratio = 0,
           sigma1_angle = 0;             ///< a (m), UCS (Pa), sigma1/sigma3, degrees
    double       sigma1 = 0, sigma3 = 0; ///< the in-situ stress, compression positive (Pa)
    bool         excavate    = true;
    unsigned int stages      = default_stages;
    double       zone_radius = 0, initiation_fraction = 0, margin = 0, band_width = 0;
    coupling::FarFieldOptions far_field;
    unsigned int              exchange_interval = 100, coarse_every = 0;
    double                    ratio_tolerance = 0, anchor_tolerance = 0;
    std::uint64_t             max_stage_steps = 60000, min_stage_steps = 2000, quiet_steps = 1000;
    double                    installation_tolerance = 0, failure_density = 0;
    /// Tunnel/release = at once: one stage, the supports dropped at once with no predictor,
    /// dynamic_steps explicit steps, then the relaxation with a coarse correction every
    /// release_coarse_every exchanges (coupling::StageControl). track_energy: the DEM's
    /// energy accounting (Tunnel/track energy).
    bool          release_at_once      = false;
    std::uint64_t dynamic_steps        = 2000;
    unsigned int  release_coarse_every = 1;
    bool          track_energy         = false;
    /// The creep hold after the last stage (Creep/hold): its duration and stepper, and the
    /// times in the hold (s) of its crack maps.
    bool                hold = false, settle_in_situ = true;
    CreepSettings       creep;
    std::vector<double> map_times;

    /// Measured UCS of the seed material: cases/lab/seed_uniaxial.prm (16 x 32 m, walled
    /// genesis with the floaters kept, platens at 0.025 m/s) over 5 seeds, 40.8 +- 1.4 MPa
    /// (docs/lab_calibration.md); with Specimen/floaters = remove (a material with holes
    /// where the floaters were) 33.1 +- 2.2 MPa.
    static constexpr double default_sigma_c       = 40.8e6;
    static constexpr double default_sigma_c_holes = 33.1e6;
    /// Tunnel/stages unless set: the only value Tunnel/release = at once accepts (it releases
    /// the supports in one step).
    static constexpr unsigned int default_stages = 5;

    bool
    full_particle_model() const
    {
      return !far_field.coupled;
    }
    /// The sigma_max axis (rad): perpendicular to sigma1.
    double
    theta_max() const
    {
      return (sigma1_angle + 90) * M_PI / 180;
    }

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);

  private:
    /// The Specimen and Bonds entries (the shared blocks and the tunnel's own), read into
    /// these members.
    std::vector<ParameterBlock>
    dem_blocks();
    /// The Creep entries: the stepper's (creep_block) and the hold's own.
    std::vector<ParameterBlock>
         creep_blocks();
    bool unbreakable_ = false; ///< Bonds/unbreakable
  };

  /// The radii of a run and its in-situ stress (tension positive).
  struct Geometry
  {
    Mat2   sigma0;
    double rmean    = 0;
    double box_half = 0, t_bound = 0; ///< full particle model: the box and its boundary layer
    double r_in = 0, r_out = 0;       ///< the band
    double r_pack = 0;                ///< the packing's disc (the box's half side if full)
    double r_meas = 0;                ///< the zone's mean stress over r < r_meas
  };

  /// The radii of a run (the zone from the elastic pre-analysis unless given) and its report
  /// line; throws InputError if the far field does not hold the zone.
  Geometry
  make_geometry(const Parameters &p, dealii::ConditionalOStream &pcout);
  /// The particle zone's domain: the packing's disc (or box) and a margin.
  dem::Domain
  zone_domain(const Parameters &p, const Geometry &g);

  /// The balls of a fresh run before they go into the simulation.
  struct Packing
  {
    std::vector<dem::Balls::Record> balls;
    double                          porosity = 0;
  };
  /// A hexagonal lattice or a tiled periodic cell over the zone (Specimen/packing).
  Packing
  make_packing(const RunContext &ctx, const Parameters &p, const Geometry &g, Progress &progress);

  /// Normal and shear stiffness of a bonded pair of balls of radius r (N/m): contact and
  /// parallel bond, the contact alone with contact bonds, the interface with flat joints.
  std::pair<double, double>
  pair_stiffness(const Parameters &p, double r);
  /// The band (or the full model's boundary balls) and the ties' stiffness k_p.
  coupling::OverlapParameters
  overlap_parameters(const Parameters &p, const Geometry &g, double k_pair, bool restored);
  /// The quasi-static relaxation's control (the stages add their minimum and quiet steps).
  coupling::RelaxControl
  relax_control(const Parameters &p, const Geometry &g);

  /// The in-situ state's measures (Report::in_situ).
  struct InSituMeasures
  {
    double               zone_error = 0, ring_error = 0;
    coupling::BandStress band;
    long                 cracks = 0, tie_balls = 0;
    dem::Vec2            tie_sum       = dem::Vec2::Zero();
    double               tie_magnitude = 0;
  };

  /// The state a run carries from phase to phase; fields() is what the checkpoints save.
  struct State
  {
    unsigned int                                stage0 = 0; ///< stages done when the run started
    unsigned int                                stages_done = 0; ///< written with each checkpoint
    std::uint64_t                               total_steps = 0;
    coupling::InSituState                       in_situ;
    long                                        n_bonds  = 0;
    double                                      porosity = 0;
    InSituMeasures                              measures;
    coupling::Opening                           opening;
    std::vector<dem::BallId>                    wall_ids; ///< opening.wall as lists (rank 0)
    std::vector<dem::Vec2>                      wall_x;
    std::uint64_t                               stages_bytes = 0;
    std::vector<std::pair<double, std::string>> vtk_entries;
    // A checkpoint inside a stage (at an exchange): the stage whose relaxation it interrupted
    // (0: none) and the relaxation's state, from which the resumed run continues that stage.
    unsigned int         stage_running = 0;
    coupling::RelaxState relax_state;
    // Stages that ended at `maximum stage steps` still breaking bonds or out of balance, and
    // whether the last one did: its cracks were still forming, so r_f is a lower bound.
    long stages_not_converged = 0;
    long last_stage_converged = 1;
    // The release all at once: the end of its dynamic phase (step count of the stage, cracks,
    // wall convergence at crown and side wall) and the largest kinetic energy at its
    // exchanges; the energy accounts at the excavation (Tunnel/track energy: damping, slip,
    // dashpot work, bond break energy).
    std::uint64_t dynamic_end_steps = 0;
    long          dynamic_end_cracks = 0;
    double        dynamic_end_uc = 0, dynamic_end_us = 0, dynamic_end_rf = 0;
    double        dynamic_peak_kinetic = 0;
    double        energy0[4] = {0, 0, 0, 0};
    // The creep hold: where it is (coupling::run_creep_hold; its stops are the crack maps),
    // its start's wall convergence at crown and side wall, supports' work and cracks, and
    // creep.csv's length.
    coupling::CreepHoldState hold;
    double                   hold_uc0 = 0, hold_us0 = 0, hold_w0 = 0;
    long                     hold_cracks0 = 0;
    std::uint64_t            creep_bytes  = 0;

    /// The checkpoint's scene bytes: fields(), the stage history's bytes, the snapshots.
    void
    write(dem::ByteWriter                                   &w,
          std::uint64_t                                      history_bytes,
          const std::vector<std::pair<double, std::string>> &vtk)
    {
      fields([&](const auto &v) { w.put(v); });
      w.put(history_bytes);
      w.put(static_cast<std::uint64_t>(vtk.size()));
      for (const auto &e : vtk)
        {
          w.put(e.first);
          w.put(e.second);
        }
    }
    /// What write() wrote.
    void
    read(dem::ByteReader &r)
    {
      fields([&](auto &v) { r.get(v); });
      stage0 = stages_done;
      r.get(stages_bytes);
      vtk_entries.resize(r.get<std::uint64_t>());
      for (auto &e : vtk_entries)
        {
          r.get(e.first);
          r.get(e.second);
        }
    }

    /// The checkpointed figures and lists, in one order for writing and for reading.
    template <typename IO>
    void
    fields(IO &&io)
    {
      io(stages_done);
      io(total_steps);
      io(in_situ.eps);
      io(in_situ.sigma);
      io(in_situ.lame.lambda);
      io(in_situ.lame.mu);
      io(n_bonds);
      io(porosity);
      io(opening.removed);
      io(measures.zone_error);
      io(measures.ring_error);
      io(measures.band.mean_error);
      io(measures.band.scatter);
      io(measures.cracks);
      io(measures.tie_sum);
      io(measures.tie_magnitude);
      io(measures.tie_balls);
      io(opening.supports.ids);
      io(opening.supports.force);
      io(opening.supports.x);
      io(wall_ids);
      io(wall_x);
      io(stage_running);
      io(relax_state.result.steps);
      io(relax_state.result.exchanges);
      io(relax_state.result.ratio);
      io(relax_state.result.anchor_change);
      io(relax_state.last_break);
      io(relax_state.last_cracks);
      io(stages_not_converged);
      io(last_stage_converged);
      io(dynamic_end_steps);
      io(dynamic_end_cracks);
      io(dynamic_end_uc);
      io(dynamic_end_us);
      io(dynamic_end_rf);
      io(dynamic_peak_kinetic);
      for (double &e : energy0)
        io(e);
      io(hold.running);
      io(hold.creep);
      io(hold.t0);
      io(hold_uc0);
      io(hold_us0);
      io(hold_w0);
      io(hold_cracks0);
      io(hold.converged);
      io(hold.stops_done);
      io(creep_bytes);
    }
  };
  /// Where the in-situ set-up is at one of its safe points (an exchange of the installation's
  /// relaxations or of the coupled in-situ relaxation) and what it has done: the scene bytes
  /// of a checkpoint of the phase "in-situ" (the zone's balls are the simulation's part).
  struct SetupPoint
  {
    /// installation: inside install_in_situ at `installation`; coupled: inside the coupled
    /// in-situ relaxation at `coupled`.
    enum class Where : std::uint32_t
    {
      installation = 0,
      coupled      = 1
    };
    Where                 where = Where::installation;
    coupling::InSituPoint installation;
    coupling::RelaxState  coupled;
    std::uint64_t         total_steps = 0, installation_bytes = 0; ///< installation.csv's length
    long                  n_bonds       = 0;
    double                porosity      = 0;
    Mat2                  sigma_genesis = Mat2::Zero(); ///< the zone's stress as made
    coupling::InSituState in_situ;

    /// The figures, in one order for writing and for reading.
    template <typename IO>
    void
    fields(IO &&io)
    {
      io(where);
      io(installation.iteration);
      io(installation.part);
      io(installation.steps);
      for (coupling::RelaxState *s : {&installation.relax, &coupled})
        {
          io(s->result.steps);
          io(s->result.exchanges);
          io(s->result.ratio);
          io(s->result.anchor_change);
          io(s->last_break);
          io(s->last_cracks);
        }
      io(total_steps);
      io(installation_bytes);
      io(n_bonds);
      io(porosity);
      io(sigma_genesis);
      io(in_situ.eps);
      io(in_situ.sigma);
      io(in_situ.lame.lambda);
      io(in_situ.lame.mu);
      io(in_situ.steps);
    }
  };

  /// The figures of the results, from the measurements to the summary and the report.
  struct Results
  {
    std::vector<dem::Crack>         cracks;        ///< gathered on rank 0
    std::vector<dem::Balls::Record> all;           ///< gathered on rank 0
    double                          theta_max = 0; ///< the sigma_max axis
    std::array<double, 2>           rf_side{};     ///< depth of failure: crown and invert (m)
    double                          rf = 0, martin = 0;
    double                          rf_rings = 0; ///< the same on the fixed ring grid (m)
    double uc = 0, us = 0, uc_k = 0, us_k = 0, uc_e = 0, us_e = 0; ///< u_r: crown, side wall
    double st_crown = 0, st_crown_k = 0, st_side = 0, st_side_k = 0;
  };

  /// Each notch's sector for the depth of failure: +-15 degrees of the sigma_max axis (rad).
  constexpr double notch_half_angle = 15 * M_PI / 180;

  /// The installation's record: installation.csv and a report line per iteration.
  class InstallationLog
  {
  public:
    explicit InstallationLog(const RunContext &ctx);
    /// installation.csv of a resumed set-up, continued from its length at the checkpoint.
    InstallationLog(const RunContext &ctx, std::uint64_t bytes);
    void
    operator()(const coupling::InSituIteration &i);
    /// Bytes of installation.csv so far (rank 0): what a checkpoint records.
    std::uint64_t
    bytes()
    {
      return csv_.bytes();
    }

  private:
    CsvWriter                   csv_;
    dealii::ConditionalOStream &pcout_;
  };

  /// What the report of a run reads (tunnel_report.cc).
  struct Report
  {
    const RunContext                &ctx;
    const Parameters                &prm;
    const Geometry                  &g;
    const State                     &state;
    const dem::Simulation           &sim;
    const coupling::OverlapCoupling &cpl;
    coupling::FarFields             &far;
    bool                             resuming;

    /// stages.csv: a new one, or the checkpoint's continued.
    CsvWriter
    stage_history() const;
    /// One stage: the wall's convergence, its row of stages.csv, its report line, the
    /// snapshots and its crack map.
    void
    stage(CsvWriter                   &history,
          unsigned int                 k,
          double                       lambda,
          const coupling::RelaxResult &r,
          BallVtkSeries               &vtk,
          BondVtkSeries               &bond_vtk) const;
    /// The depth of failure of the present cracks: z.cracks, z.all, z.rf_side, z.rf,
    /// z.rf_rings, z.martin, z.theta_max. Collective.
    void
    depth_of_failure(Results &z) const;
    /// The wall's convergence at crown and side wall now (m, positive inward; all ranks) and
    /// the depth of failure in `z`. Collective.
    std::pair<double, double>
    convergence(Results &z) const;
    /// A crack map with the depth of failure drawn in (crack_map_wall.svg's layout) at `file`
    /// (rank 0), its title after `when`.
    void
    wall_crack_map(const Results &z, const std::string &file, const std::string &when) const;
    /// The analyses of the final state: depth of failure, wall convergence against Kirsch and
    /// against the elastic solution of the same box, sigma_theta beside the wall (and its
    /// profile). Collective.
    Results
    analyse() const;
    /// The in-situ state: the report line and its summary keys.
    void
    in_situ(Summary &summary) const;
    /// sigma_theta in sector rings of 4 R_mean from the wall to the band, crown and side wall,
    /// both measures against their references (sigma_theta_profile.csv and .svg).
    void
    sigma_theta_profile(const coupling::WallStress &ws, double theta_max) const;
    /// The results: summary keys, cracks.csv, the crack maps, the report line and warnings.
    void
    results(const Results &z, Summary &summary) const;
  };
} // namespace cairn::tunnel
