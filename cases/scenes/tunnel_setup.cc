// The tunnel scene's set-up: its parameters (cases/tunnel.prm documents a run; the far field's
// options are coupling::FarFieldOptions'), the geometry they give and the packing of the zone.
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "cases/driver/checkpoint.h"
#include "cases/driver/output.h"
#include "cases/scenes/tunnel.h"
#include "coupling/pre_analysis.h"
#include "dem/error.h"

namespace cairn::tunnel
{
  using dem::Vec2;

  namespace
  {
    /// The seed's material (Wang et al. 2009): radii in [0.16, 0.24] m, a periodic cell of
    /// 8 m tiled over the zone, the floaters kept.
    SpecimenDefaults
    specimen_defaults()
    {
      SpecimenDefaults d;
      d.entries        = SpecimenDefaults::Entries::tiled_cell;
      d.minimum_radius = "0.16";
      d.maximum_radius = "0.24";
      d.radius_note    = "mean 0.2 m as the seed; a spread avoids a crystal";
      d.density        = "2700";
      d.porosity       = "0.16";
      d.cell_size      = "8";
      d.maximum_steps  = "200000";
      d.floaters       = "keep";
      return d;
    }

    /// Seed Table 2's parallel bonds: Ebar_c = E_c = 20 GPa, kbar_n/kbar_s = 1; strengths of
    /// 30 MPa with a narrow spread.
    BondDefaults
    bond_defaults()
    {
      BondDefaults d;
      d.modulus               = "20e9";
      d.stiffness_ratio       = "1";
      d.tensile_strength_mean = "30e6";
      d.tensile_strength_std  = "0.3e6";
      d.shear_strength_mean   = "30e6";
      d.shear_strength_std    = "0.3e6";
      d.cohesion_mean         = "30e6"; // flat joints: c_b = the shear strength
      d.cohesion_std          = "0.3e6";
      d.gap                   = "1e-4";
      return d;
    }
  } // namespace

  std::vector<ParameterBlock>
  Parameters::dem_blocks()
  {
    std::vector<ParameterBlock> blocks;
    blocks.push_back(specimen_block(specimen, specimen_defaults()));
    ParameterBlock own_specimen("Specimen");
    own_specimen.add("packing",
                     packing,
                     "random",
                     dealii::Patterns::Selection("random|lattice"),
                     "random: periodic-cell genesis tiled over the zone; lattice: "
                     "hexagonal lattice of equal touching discs (coupling tests).");
    blocks.push_back(own_specimen);
    // Bonds/type: parallel (the default), contact or flat joint, with the flat joints' entries.
    blocks.push_back(bond_block(bonds, bond_defaults()));
    ParameterBlock own_bonds("Bonds");
    own_bonds.add("unbreakable",
                  unbreakable_,
                  "false",
                  dealii::Patterns::Bool(),
                  "Elastic tests: bonds never break.");
    own_bonds.add_flag("install at",
                       bonds_in_situ,
                       "genesis",
                       dealii::Patterns::Selection("genesis|in-situ"),
                       "genesis: at the packing's small isotropic stress, before the "
                       "in-situ stress is applied (PFC's order; the bonds then carry their "
                       "share of the in-situ stress as a pre-compression); in-situ: once the "
                       "zone carries the in-situ stress (rock cemented under its overburden: "
                       "the bonds carry only what the excavation adds; the far field gets "
                       "the bonded zone's constants from a probe strain).",
                       "in-situ");
    own_bonds.after_parse([this] {
      if (unbreakable_)
        bonds.strengths.tensile_mean = bonds.strengths.shear_mean = 1e300;
    });
    blocks.push_back(own_bonds);
    return blocks;
  }

  std::vector<ParameterBlock>
  Parameters::creep_blocks()
  {
    // A first creep step of 10 s (the stages last a fraction of a second), equilibria to an
    // unbalanced ratio of 1e-4 (the stages' 1e-3 leaves force noise near the force change
    // tolerance), one year; the drop counts losses only (the contacts near the wall that the
    // excavation unloaded gain force as their Kelvin units recover).
    CreepDefaults d;
    d.duration                  = "31557600";
    d.initial_step              = "10";
    d.equilibrium_ratio         = "1e-4";
    d.maximum_equilibrium_steps = "60000";
    d.drop_measure              = "loss"; // the excavation unloads contacts near the wall
    std::vector<ParameterBlock> blocks;
    blocks.push_back(creep_block(creep, d));
    ParameterBlock own("Creep");
    own.add("hold",
            hold,
            "false",
            dealii::Patterns::Bool(),
            "After the last stage, hold the excavated tunnel for Creep/duration of physical "
            "time by creep steps, each followed by the coupled equilibrium (docs/creep.md, "
            "the tunnel in time): creep.csv, creep.svg and the crack maps at Creep/crack map "
            "times; the final analysis is that of the end of the hold. Linear contacts do not "
            "creep: the hold is skipped.");
    own.add("settle in-situ",
            settle_in_situ,
            "true",
            dealii::Patterns::Bool(),
            "With Creep/hold: once the zone carries the in-situ stress, every viscoelastic "
            "contact (and viscous flat-joint element, Bonds/viscous) is put at rest at its "
            "force (u_k = f/K_k; Simulation::"
            "settle_viscous_units): the rock has carried the in-situ stress for ever, only what "
            "the excavation adds creeps in the hold. false: the in-situ forces creep in the "
            "hold as well (a zone loaded the moment before the excavation).");
    own.add_text("crack map times",
                 "86400, 2592000, 31557600",
                 dealii::Patterns::List(dealii::Patterns::Double(0)),
                 "Times in the hold (s) of its crack maps crack_map_creep_<days>d.svg (1 day, "
                 "30 days, one year); times past Creep/duration are left out.",
                 [this](const std::string &text) {
                   map_times.clear();
                   for (const auto &t : dealii::Utilities::split_string_list(text))
                     map_times.push_back(std::stod(t));
                   std::sort(map_times.begin(), map_times.end());
                 });
    blocks.push_back(own);
    return blocks;
  }

  void
  Parameters::declare(dealii::ParameterHandler &prm)
  {
    // Seed Table 2: E_c = 20 GPa (k_n = t E_c), k_n/k_s = 1, friction 0.5; Kelvin springs
    // K_m = K_k = 1e8 N/m (normal and shear).
    DemDefaults d = seed_table2_defaults();
    d.kelvin_ck   = 1e6;
    declare_dem_parameters(prm, d);
    Parameters p;
    for (const auto &b : p.dem_blocks())
      b.declare(prm);
    for (const auto &b : p.creep_blocks())
      b.declare(prm);
    prm.enter_subsection("Tunnel");
    prm.declare_entry("radius", "13", dealii::Patterns::Double(), "a (m)");
    prm.declare_entry("sigma_c",
                      "0",
                      dealii::Patterns::Double(),
                      "UCS of the particle material (Pa) for Martin's depth of failure "
                      "and the zone size; 0 = the value measured by cases/lab/"
                      "seed_uniaxial.prm for the Table 2 material (docs/tunnel.md): 40.8 MPa, "
                      "33.1 MPa with Specimen/floaters = remove.");
    prm.declare_entry("sigma_max over sigma_c",
                      "1.0",
                      dealii::Patterns::Double(),
                      "Sets the in-situ stress: sigma_max = 3 sigma1 - sigma3 (wall).");
    prm.declare_entry("stress ratio", "2", dealii::Patterns::Double(), "sigma1/sigma3");
    prm.declare_entry("sigma1 angle", "0", dealii::Patterns::Double(), "degrees from horizontal");
    prm.declare_entry("excavate",
                      "true",
                      dealii::Patterns::Bool(),
                      "false: stop after the in-situ state (the patch test).");
    prm.declare_entry("stages",
                      std::to_string(Parameters::default_stages),
                      dealii::Patterns::Integer(1),
                      "Tunnel/release = staged: the supports released in this many equal "
                      "steps. Tunnel/release = at once releases them in one step and does "
                      "not use it: another value than the default with at once is an error.");
    prm.declare_entry("zone radius",
                      "0",
                      dealii::Patterns::Double(),
                      "Inner radius of the band (m); 0 = from the elastic pre-analysis.");
    prm.declare_entry("initiation fraction",
                      "0.333",
                      dealii::Patterns::Double(),
                      "Pre-analysis: the zone covers sigma1 - sigma3 > this x sigma_c.");
    prm.declare_entry("margin", "2", dealii::Patterns::Double(), "m beyond the pre-analysis");
    prm.declare_entry("band width", "3", dealii::Patterns::Double(), "m");
    coupling::FarFieldOptions::declare(prm);
    prm.declare_entry("exchange interval", "100", dealii::Patterns::Integer(1), "steps");
    prm.declare_entry("coarse correction interval",
                      "0",
                      dealii::Patterns::Integer(0),
                      "Exchanges between coarse corrections (coupling/README.md); 0 = none.");
    prm.declare_entry("ratio tolerance",
                      "1e-3",
                      dealii::Patterns::Double(),
                      "Equilibrium: unbalanced-force ratio below this ...");
    prm.declare_entry("anchor tolerance",
                      "1e-5",
                      dealii::Patterns::Double(),
                      "... and anchors moving less than this x the mean radius.");
    prm.declare_entry("maximum stage steps", "60000", dealii::Patterns::Integer(1), "");
    prm.declare_entry("minimum stage steps",
                      "2000",
                      dealii::Patterns::Integer(0),
                      "An excavation stage runs at least this long (several wave transits "
                      "of the zone: the elastic predictor leaves the wall close to "
                      "equilibrium, cracking takes longer to show).");
    prm.declare_entry("quiet steps",
                      "1000",
                      dealii::Patterns::Integer(0),
                      "A stage is in equilibrium only when no bond broke in its last this "
                      "many steps (progressive failure).");
    prm.declare_entry(
      "release",
      "staged",
      dealii::Patterns::Anything(),
      "staged: the supports released in Tunnel/stages equal steps, each started by the elastic "
      "predictor and relaxed to equilibrium. at once: the seed's procedure (PFC's): one stage, "
      "the supports dropped to zero in one step with no predictor (Tunnel/stages is not used "
      "and must stay at its default), "
      "the zone cycled dynamically for Tunnel/dynamic steps explicit steps with the far-field "
      "exchanges (the far field stays quasi-static), then relaxed like a stage (minimum, "
      "quiet and maximum stage steps counted after the dynamic phase) with a coarse correction "
      "every Tunnel/release coarse interval exchanges: the far field's quasi-static response, "
      "which the band exchanges alone pass on too slowly, not physics of the release, so "
      "only after the dynamic phase.");
    prm.declare_entry("dynamic steps",
                      "2000",
                      dealii::Patterns::Integer(0),
                      "Tunnel/release = at once: explicit steps after the release before the "
                      "relaxation and its coarse corrections start (2000 steps of the seed "
                      "material: 0.036 s, in which a P wave of about 3.9 km/s crosses a 25 m "
                      "zone's radius 5 times).");
    prm.declare_entry("release coarse interval",
                      "1",
                      dealii::Patterns::Integer(0),
                      "Tunnel/release = at once: exchanges between coarse corrections after "
                      "the dynamic phase (1: at every exchange; measured on the elastic lattice "
                      "of cases/verification/coupling_kirsch.prm: every 5th leaves the side "
                      "wall 18 % short of equilibrium after 20 000 steps, every one 5 %, and "
                      "settles in 31 500); 0 = none. At low local damping a correction at "
                      "every exchange diverges (the seed material at 1.5 with damping 0.1 "
                      "stops at the overlap guard; every 5th converges there, docs/tunnel.md); "
                      "0 is stable at any damping but slow.");
    prm.declare_entry("track energy",
                      "false",
                      dealii::Patterns::Bool(),
                      "The DEM's energy accounts over the excavation in summary.json: local "
                      "damping, Coulomb slip, the Damping/viscous dashpots (not the Kelvin "
                      "units'), bond break energy (excavation_*_J); slower. Not on a resumed "
                      "run.");
    prm.declare_entry("installation tolerance",
                      "0.005",
                      dealii::Patterns::Double(),
                      "Relative error of the zone's mean stress at the in-situ state.");
    prm.declare_entry("failure density",
                      "0.1",
                      dealii::Patterns::Double(),
                      "Depth of failure: a window (2 R_mean wide, +-15 degrees) is failed "
                      "when this fraction of its bonds broke (docs/tunnel.md). May differ on "
                      "--resume: a finished run resumed from its last checkpoint re-reads "
                      "its depth with another value in seconds.");
    prm.leave_subsection();
  }

  void
  Parameters::parse(dealii::ParameterHandler &prm)
  {
    dem = parse_dem_parameters(prm);
    for (const auto &b : dem_blocks())
      b.parse(prm);
    for (const auto &b : creep_blocks())
      b.parse(prm);
    prm.enter_subsection("Tunnel");
    radius                 = prm.get_double("radius");
    sigma_c                = prm.get_double("sigma_c");
    sigma_max_over_sigma_c = prm.get_double("sigma_max over sigma_c");
    stress_ratio           = prm.get_double("stress ratio");
    sigma1_angle           = prm.get_double("sigma1 angle");
    excavate               = prm.get_bool("excavate");
    stages                 = prm.get_integer("stages");
    zone_radius            = prm.get_double("zone radius");
    initiation_fraction    = prm.get_double("initiation fraction");
    margin                 = prm.get_double("margin");
    band_width             = prm.get_double("band width");
    far_field.parse(prm, "Tunnel");
    exchange_interval         = prm.get_integer("exchange interval");
    coarse_every              = prm.get_integer("coarse correction interval");
    ratio_tolerance           = prm.get_double("ratio tolerance");
    anchor_tolerance          = prm.get_double("anchor tolerance");
    max_stage_steps           = prm.get_integer("maximum stage steps");
    min_stage_steps           = prm.get_integer("minimum stage steps");
    quiet_steps               = prm.get_integer("quiet steps");
    installation_tolerance    = prm.get_double("installation tolerance");
    const std::string release = prm.get("release");
    if (release != "staged" && release != "at once")
      throw InputError("Tunnel/release: must be \"staged\" or \"at once\", got \"" + release +
                       "\"");
    release_at_once      = release == "at once";
    dynamic_steps        = prm.get_integer("dynamic steps");
    release_coarse_every = prm.get_integer("release coarse interval");
    track_energy         = prm.get_bool("track energy");
    if (release_at_once && stages != Parameters::default_stages)
      throw InputError("Tunnel/stages: " + std::to_string(stages) +
                       " stages with Tunnel/release = at once, which releases the supports "
                       "in one step; use Tunnel/release = staged or leave Tunnel/stages at " +
                       std::to_string(Parameters::default_stages));
    if (release_at_once)
      stages = 1;
    dem.sim.track_energy = dem.sim.track_energy || track_energy;
    failure_density      = prm.get_double("failure density");
    prm.leave_subsection();
    if (sigma_c == 0)
      sigma_c = specimen.genesis.keep_floaters ? default_sigma_c : default_sigma_c_holes;
    require_positive("Tunnel/radius", radius);
    require_positive("Tunnel/sigma_c", sigma_c);
    require_positive("Tunnel/sigma_max over sigma_c", sigma_max_over_sigma_c);
    if (!(stress_ratio >= 1))
      throw InputError("Tunnel/stress ratio: sigma1/sigma3 must be at least 1");
    require_positive("Tunnel/band width", band_width);
    require_non_negative("Tunnel/zone radius", zone_radius);
    far_field.check();
    if (zone_radius > 0 && !(zone_radius > radius || !excavate))
      throw InputError("Tunnel/zone radius: must exceed the tunnel radius");
    require_in_half_open("Tunnel/initiation fraction", initiation_fraction, 0, 1);
    require_non_negative("Tunnel/margin", margin);
    require_positive("Tunnel/ratio tolerance", ratio_tolerance);
    require_positive("Tunnel/anchor tolerance", anchor_tolerance);
    require_positive("Tunnel/installation tolerance", installation_tolerance);
    // A window fails when its broken bonds reach this fraction of the bonds it held: 0 would
    // fail every window, above 1 none.
    require_in_half_open("Tunnel/failure density", failure_density, 0, 1);
    if (max_stage_steps < std::max(min_stage_steps, quiet_steps))
      throw InputError("Tunnel/maximum stage steps: must not be below the minimum stage "
                       "steps nor the quiet steps (" +
                       std::to_string(std::max(min_stage_steps, quiet_steps)) + "), got " +
                       std::to_string(max_stage_steps));
    require_positive("Specimen/minimum radius", specimen.genesis.rmin);
    if (!(specimen.genesis.rmax >= specimen.genesis.rmin))
      throw InputError("Specimen/maximum radius: must not be below the minimum radius");
    check_bond_settings(bonds, dem.ball_law);
    // sigma_max = 3 sigma1 - sigma3 = (3 k0 - 1) sigma3.
    sigma3 = sigma_max_over_sigma_c * sigma_c / (3 * stress_ratio - 1);
    sigma1 = stress_ratio * sigma3;
  }

  /// The radii of the run: the zone from the pre-analysis unless given, its band, the packing.
  Geometry
  make_geometry(const Parameters &p, dealii::ConditionalOStream &pcout)
  {
    const bool full = p.full_particle_model();
    Geometry   g;
    g.sigma0   = coupling::in_situ_stress(p.sigma1, p.sigma3, p.sigma1_angle);
    g.rmean    = 0.5 * (p.specimen.genesis.rmin + p.specimen.genesis.rmax);
    g.box_half = 0.5 * p.far_field.width;     // full particle model: boundary balls in the
    g.t_bound  = 4 * p.specimen.genesis.rmax; // box's outer 2 x 2 R_max
    const coupling::PreAnalysis pre = full || p.zone_radius > 0 ?
                                        coupling::PreAnalysis{p.zone_radius, false} :
                                        coupling::pre_analysis({p.radius,
                                                                p.sigma1,
                                                                p.sigma3,
                                                                p.sigma1_angle,
                                                                0.25,
                                                                p.initiation_fraction * p.sigma_c,
                                                                p.margin,
                                                                6});
    g.r_in                          = full ? g.box_half - g.t_bound : pre.r_in;
    g.r_out                         = full ? g.box_half : g.r_in + p.band_width;
    pcout << "tunnel: a = " << p.radius << " m, sigma1 = " << p.sigma1 / 1e6
          << " MPa, sigma3 = " << p.sigma3 / 1e6
          << " MPa (sigma_max/sigma_c = " << p.sigma_max_over_sigma_c
          << ", sigma_c = " << p.sigma_c / 1e6 << " MPa); "
          << (full ? "full particle model of the " : "particle zone r < ")
          << (full ? p.far_field.width : g.r_in)
          << (full ? " m box, boundary balls in its outer " : " m, band to ")
          << (full ? g.t_bound : g.r_out) << " m" << std::endl;
    if (pre.at_reach)
      pcout << "tunnel: warning: the elastic sigma1 - sigma3 exceeds the crack-initiation "
            << "level (Tunnel/initiation fraction x sigma_c = "
            << p.initiation_fraction * p.sigma_c / 1e6 << " MPa; in situ "
            << (p.sigma1 - p.sigma3) / 1e6 << " MPa) out to " << 6.0
            << " a, where the pre-analysis stops: the zone is "
            << "that wide, not where failure can reach; set Tunnel/zone radius "
            << "(docs/tunnel.md uses 25-35 m at these loads)" << std::endl;
    // The packing: balls with centres in the disc r <= r_out + 2 R_max, so that every
    // contact with its middle inside the band (weight > 0) exists: missing partners at the
    // edge would push the band outward by about (R/W) sigma (measured: 2.5 % of the stress).
    g.r_pack = full ? g.box_half : g.r_out + 2 * p.specimen.genesis.rmax;
    g.r_meas = g.r_in - 2 * p.specimen.genesis.rmax; // mean stress over r < r_meas
    if (!full && !(g.box_half > g.r_pack))
      {
        std::ostringstream m;
        m << "Tunnel/far field width: " << p.far_field.width << " m does not hold the "
          << "particle zone and its band (balls out to r = " << g.r_pack
          << " m): it must exceed twice that";
        throw InputError(m.str());
      }
    return g;
  }

  /// The particle zone's domain: the packing's disc (or box) and a margin.
  dem::Domain
  zone_domain(const Parameters &p, const Geometry &g)
  {
    const double ext = g.r_pack + 4 * p.specimen.genesis.rmax;
    dem::Domain  domain;
    domain.lo = Vec2(-ext, -ext);
    domain.hi = Vec2(ext, ext);
    return domain;
  }

  /// The balls of a fresh run (a hexagonal lattice or a tiled periodic cell) and its
  /// porosity.
  Packing
  make_packing(const RunContext &ctx, const Parameters &p, const Geometry &g, Progress &progress)
  {
    const dem::SpecimenParameters &sp   = p.specimen.genesis;
    const double                   half = g.box_half, r_pack = g.r_pack;
    const bool                     full    = p.full_particle_model();
    auto                           in_pack = [&](const Vec2 &x) {
      return full ? std::max(std::abs(x.x()), std::abs(x.y())) <= half - sp.rmax :
                                              x.norm() <= r_pack;
    };
    Packing packing;
    auto   &balls = packing.balls;
    if (p.packing == "lattice")
      {
        const double L = 2 * sp.rmax, h = L * std::sqrt(3.0) / 2;
        const long   n  = static_cast<long>(std::ceil(r_pack / L)) + 1;
        long         id = 0;
        for (long r = -n; r <= n; ++r)
          for (long c = -n; c <= n; ++c)
            {
              const Vec2 x((c + 0.5 * (std::abs(r) % 2)) * L, r * h);
              if (in_pack(x))
                balls.push_back(dem::Simulation::make_ball(id++, x, sp.rmax, sp.density));
            }
        packing.porosity = 1 - M_PI / (2 * std::sqrt(3.0));
        return packing;
      }
    ctx.pcout << "tunnel: genesis of a periodic cell " << sp.width << " m ..." << std::endl;
    // Genesis with linear contacts of the same stiffness whatever the model: linear and
    // Kelvin runs start from the same packing.
    // Checkpoints at the genesis' safe points; a genesis checkpoint resumes here.
    const dem::GenesisCheckpoints genesis = genesis_checkpoints(ctx.checkpoint);
    const dem::Specimen           cell    = dem::make_periodic_specimen(
      ctx.comm,
      sp,
      p.dem.sim,
      p.dem.genesis_law,
      [&](const dem::Simulation &s, const char *phase) { progress.update(s, -1, phase); },
      ctx.checkpoint ? &genesis : nullptr);
    balls = dem::tile_specimen(cell, Vec2(-r_pack, -r_pack), Vec2(r_pack, r_pack), in_pack);
    packing.porosity = cell.porosity;
    ctx.pcout << "tunnel: cell of " << cell.balls.size() << " balls, porosity " << cell.porosity
              << "; tiled: " << balls.size() << " balls" << std::endl;
    return packing;
  }

  std::pair<double, double>
  pair_stiffness(const Parameters &p, const double r)
  {
    if (p.bonds.type == BondType::flat_joint)
      {
        // The interface replaces the contact: its stresses over its length 2 Rbar.
        const auto sec = p.bonds.joint.section(r, r);
        return {sec.kn * 2 * sec.rbar, sec.ks * 2 * sec.rbar};
      }
    const double kn =
      std::visit([](const auto &l) { return l.normal_stiffness(); }, p.dem.ball_law);
    const double ks = std::visit([](const auto &l) { return l.shear_stiffness(); }, p.dem.ball_law);
    if (p.bonds.contact())
      return {kn, ks}; // contact bonds: the contact springs alone
    const auto sec = p.bonds.law.section(r, r);
    return {kn + sec.kn * sec.area, ks + sec.ks * sec.area};
  }

  coupling::OverlapParameters
  overlap_parameters(const Parameters &p,
                     const Geometry   &g,
                     const double      k_pair,
                     const bool        restored)
  {
    coupling::OverlapParameters op;
    op.r_inner = g.r_in;
    op.r_outer = g.r_out;
    op.penalty = p.far_field.penalty_factor * k_pair;
    if (p.full_particle_model())
      op.boundary = [half = g.box_half, t = g.t_bound](const Vec2 &x) {
        return std::max(std::abs(x.x()), std::abs(x.y())) > half - t;
      };
    op.restored = restored;
    return op;
  }

  coupling::RelaxControl
  relax_control(const Parameters &p, const Geometry &g)
  {
    coupling::RelaxControl rc;
    rc.interval         = p.exchange_interval;
    rc.max_steps        = p.max_stage_steps;
    rc.ratio_tolerance  = p.ratio_tolerance;
    rc.anchor_tolerance = p.anchor_tolerance * g.rmean;
    rc.coarse_every     = p.coarse_every;
    return rc;
  }
} // namespace cairn::tunnel
