#include "dem_parameters.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <charconv>
#include <cmath>
#include <ostream>
#include <sstream>
#include <type_traits>

#include "dem/error.h"

namespace cairn
{
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  namespace
  {
    /// The entries of a contact law (Contact, Wall contact) as read.
    struct LawSettings
    {
      std::string            model;
      double                 kn = 0, ks = 0, mu = 0;
      std::string            integrator;
      dem::BurgersParameters direction[2] = {}; ///< normal, shear
    };

    /// The blocks of a contact law in the subsection `where`; `with_model`: it has the entry
    /// `model` (Contact; Wall contact takes the same model).
    std::vector<ParameterBlock>
    law_blocks(const std::string &where, LawSettings &s, const DemDefaults &d, bool with_model)
    {
      ParameterBlock law(where);
      if (with_model)
        law.add("model",
                s.model,
                d.model,
                Selection("linear|kelvin|burgers"),
                "Contact law (for ball-ball and ball-wall contacts): linear (k_n, k_s, "
                "Coulomb friction, no tension); kelvin (generalized Kelvin: K_m in series "
                "with K_k || C_k, normal and shear, REFERENCE.md 2); burgers (kelvin plus "
                "a dashpot C_m in series). The viscoelastic constants are in the "
                "subsection Viscoelastic.");
      law.add("normal stiffness",
              s.kn,
              format_default(d.normal_stiffness),
              Double(),
              "k_n of a contact (N/m, per metre of thickness). PFC's ball modulus "
              "E_c gives k_n = t E_c for equal balls (REFERENCE.md 3).");
      law.add("shear stiffness",
              s.ks,
              format_default(d.shear_stiffness),
              Double(),
              "k_s of a contact (N/m).");
      law.add("friction",
              s.mu,
              format_default(d.friction),
              Double(),
              "Coulomb friction coefficient mu: |F_s| <= mu F_n.");
      std::vector<ParameterBlock> blocks = {law, ParameterBlock(where + "/Viscoelastic")};
      blocks.back().add("integrator",
                        s.integrator,
                        "exponential",
                        Selection("exponential|trapezoidal"),
                        "Update of the Kelvin unit: exponential (exact for a linear displacement "
                        "over the step, any dt, REFERENCE.md 2.3) or trapezoidal (Crank-Nicolson, "
                        "the seed paper's scheme with its errata corrected, REFERENCE.md 2.1).");
      const char *names[2] = {"Normal", "Shear"};
      for (int k = 0; k < 2; ++k)
        {
          dem::BurgersParameters &p = s.direction[k];
          ParameterBlock          b(where + "/Viscoelastic/" + names[k]);
          b.add("K_m",
                p.km,
                format_default(d.kelvin_km),
                Double(),
                "Series (instantaneous) spring K_m (N/m).");
          b.add("K_k",
                p.kk,
                format_default(d.kelvin_kk),
                Double(),
                "Kelvin spring K_k (N/m), in parallel with C_k.");
          b.add("C_k", p.ck, format_default(d.kelvin_ck), Double(), "Kelvin dashpot C_k (N s/m).");
          b.add("C_m", p.cm, "1e12", Double(), "Series dashpot C_m of the Burgers model (N s/m).");
          blocks.push_back(b);
        }
      return blocks;
    }

    /// The law `model` of the constants `s` read in the subsection `where`; the constants the
    /// law uses are checked (InputError naming them by their path).
    dem::ContactModel
    make_law(const LawSettings &s, const std::string &where, const std::string &model)
    {
      require_non_negative(where + "/friction", s.mu);
      if (model == "linear")
        {
          require_positive(where + "/normal stiffness", s.kn);
          require_non_negative(where + "/shear stiffness", s.ks);
          dem::LinearLaw law;
          law.kn = s.kn;
          law.ks = s.ks;
          law.mu = s.mu;
          return law;
        }
      const auto                    integrator = s.integrator == "trapezoidal" ?
                                                   dem::ViscoelasticIntegrator::trapezoidal :
                                                   dem::ViscoelasticIntegrator::exponential;
      const dem::BurgersParameters *dir        = s.direction;
      const std::string pn = where + "/Viscoelastic/Normal", ps = where + "/Viscoelastic/Shear";
      for (int k = 0; k < 2; ++k)
        {
          const std::string p = k ? ps : pn;
          require_positive(p + "/K_m", dir[k].km);
          require_positive(p + "/K_k", dir[k].kk);
          require_positive(p + "/C_k", dir[k].ck);
          if (model == "burgers")
            require_positive(p + "/C_m", dir[k].cm);
        }
      if (model == "kelvin")
        return dem::KelvinLaw({dir[0].km, dir[0].kk, dir[0].ck},
                              {dir[1].km, dir[1].kk, dir[1].ck},
                              s.mu,
                              integrator);
      if (model == "burgers")
        return dem::BurgersLaw(dir[0], dir[1], s.mu, integrator);
      throw InputError(where + "/model: unknown contact law " + model);
    }

    /// Every entry declare_dem_parameters() declares, read into `c`, the two laws and the
    /// gravity's text (checked after the laws, in parse_dem_parameters()).
    std::vector<ParameterBlock>
    dem_blocks(DemConfig &c, LawSettings (&laws)[2], std::string &gravity, const DemDefaults &d)
    {
      std::vector<ParameterBlock> blocks = law_blocks("Contact", laws[0], d, true);
      for (auto &b : law_blocks("Wall contact", laws[1], d, false))
        blocks.push_back(b);

      ParameterBlock damping("Damping");
      damping.add("local damping",
                  c.sim.local_damping,
                  format_default(d.local_damping),
                  Double(),
                  "PFC local (non-viscous) damping alpha in [0, 1): F_d = -alpha |F| sign(v) "
                  "per degree of freedom. 0.7 for quasi-static loading; 0 for dynamics.");
      damping.add("viscous normal ratio",
                  c.sim.viscous_normal,
                  "0",
                  Double(),
                  "Critical damping ratio beta_n of a normal dashpot in parallel with each "
                  "contact: c_n = 2 beta_n sqrt(m* k_n), m* the reduced mass.");
      damping.add("viscous shear ratio",
                  c.sim.viscous_shear,
                  "0",
                  Double(),
                  "Critical damping ratio beta_s of the shear dashpot.");
      blocks.push_back(damping);

      ParameterBlock body("Body force");
      body.add("gravity",
               gravity,
               d.gravity,
               dealii::Patterns::Anything(),
               "Gravitational acceleration \"g_x, g_y\" (m/s^2).");
      blocks.push_back(body);

      ParameterBlock step("Time stepping");
      step.add("time step",
               c.sim.time_step,
               format_default(d.time_step),
               Double(),
               "Time step (s); 0 = automatic: safety factor x the critical step "
               "min(sqrt(m/k), sqrt(I/k_rot)). A step above the critical one is refused.");
      step.add("safety factor",
               c.sim.safety_factor,
               format_default(d.safety_factor),
               Double(),
               "Fraction of the critical step used by the automatic step, in (0, 1].");
      step.add("allow above critical",
               c.sim.allow_above_critical,
               "false",
               Bool(),
               "Accept a time step above the critical-step estimate (stability studies "
               "only: the blow-up guard then stops an unstable run).");
      step.add("guard fraction",
               c.sim.guard_fraction,
               "0.5",
               Double(),
               "Stop the run if a ball moves more than this fraction of its radius in "
               "one step (a blow-up).");
      step.add("impact fraction",
               c.sim.impact_fraction,
               "0.1",
               Double(),
               "Stop the run if a ball moves more than this fraction of its radius in "
               "one step: a contact it meets would gain that much overlap in a single "
               "step (an impact too fast for the time step). 0 = off.");
      step.add("overlap guard",
               c.sim.overlap_guard,
               "0.5",
               Double(),
               "Stop the run if two balls (or a ball and a wall) overlap by more than "
               "this fraction of the smaller radius (a step too large, a stiffness too "
               "low for the load, an impact too fast).");
      blocks.push_back(step);

      ParameterBlock detection("Contact detection");
      detection.add("skin",
                    c.sim.skin,
                    "0",
                    Double(),
                    "Verlet skin (m): pairs closer than R_a + R_b + skin are listed; the list "
                    "is rebuilt when a ball has moved skin/2. 0 = 0.2 x the mean radius.");
      blocks.push_back(detection);

      ParameterBlock output("Output");
      output.add("progress interval",
                 c.progress_interval_s,
                 "2",
                 Double(),
                 "Wall-clock seconds between progress lines on rank 0 (0 = none).");
      output.add("vtk interval",
                 c.vtk_interval,
                 "0",
                 Integer(0),
                 "Steps between ParaView snapshots of the balls (0 = first and last only).");
      output.add("history interval",
                 c.history_interval,
                 "100",
                 Integer(1),
                 "Steps between rows of the CSV history.");
      blocks.push_back(output);
      return blocks;
    }
  } // namespace

  dem::Vec2
  parse_vec2(const std::string &name, const std::string &text)
  {
    const auto parts = dealii::Utilities::split_string_list(text, ',');
    try
      {
        if (parts.size() == 2)
          return dem::Vec2(std::stod(parts[0]), std::stod(parts[1]));
      }
    catch (const std::exception &)
      {}
    throw InputError(name + ": expected two numbers \"x, y\", got \"" + text + "\"");
  }

  ParameterBlock
  specimen_block(SpecimenSettings &s, const SpecimenDefaults &d)
  {
    const bool               tiled = d.entries == SpecimenDefaults::Entries::tiled_cell;
    dem::SpecimenParameters &g     = s.genesis;
    ParameterBlock           b("Specimen");
    if (!tiled)
      {
        b.add("width", g.width, d.width, Double(), "m");
        b.add("height", g.height, d.height, Double(), "m");
      }
    b.add("minimum radius", g.rmin, d.minimum_radius, Double(), "m");
    b.add("maximum radius",
          g.rmax,
          d.maximum_radius,
          Double(),
          d.radius_note.empty() ? "m" : "m (" + d.radius_note + ")");
    b.add("density", g.density, d.density, Double(), "kg/m^3");
    b.add("porosity", g.porosity, d.porosity, Double(), "2D target porosity");
    b.add("isotropic stress",
          g.isotropic_stress,
          d.isotropic_stress,
          Double(),
          "Mean stress installed by scaling the radii before bonding (Pa).");
    b.add("seed", g.seed, d.seed, Integer(0), "");
    if (!tiled)
      {
        b.add("stress tolerance",
              g.stress_tolerance,
              "0.05",
              Double(),
              "Genesis ends when the mean stress is within this fraction of the isotropic "
              "stress ...");
        b.add("ratio tolerance",
              g.ratio_tolerance,
              "5e-3",
              Double(),
              "... and the unbalanced-force ratio is below this.");
      }
    b.add("maximum steps", g.max_steps, d.maximum_steps, Integer(1), "Limit of the genesis steps.");
    b.add_flag("floaters",
               g.keep_floaters,
               d.floaters,
               Selection("remove|keep"),
               "balls with fewer than 3 contacts after the growth rounds: removed, or "
               "kept and grown at the end until each touches its cage (then bonded)",
               "keep");
    if (tiled)
      {
        // The cell is the genesis' container: its errors name Specimen/cell size.
        b.add("cell size",
              s.cell_size,
              d.cell_size,
              Double(0),
              "Side of the square periodic genesis cell that is tiled over the zone (m).");
        b.after_parse([&s] {
          s.container     = "periodic";
          s.genesis.width = s.genesis.height = s.cell_size;
          s.genesis.width_parameter = s.genesis.height_parameter = "Specimen/cell size";
        });
        return b;
      }
    b.add("genesis",
          s.container,
          "walls",
          Selection("walls|periodic"),
          "walls: the PFC container with servo walls; periodic: a doubly "
          "periodic cell (no walls) copied side by side to cover the specimen, "
          "which is then cut out (balls wholly inside), the way large "
          "assemblies such as the tunnel's are made.");
    b.add("cell size",
          s.cell_size,
          d.cell_size,
          Double(0),
          "Side of the square periodic cell (m); 0 = the specimen width.");
    b.add("load from",
          s.load_from,
          "",
          dealii::Patterns::Anything(),
          "A specimen file written by `save to`; empty = make one.");
    b.add("save to",
          s.save_to,
          "",
          dealii::Patterns::Anything(),
          "Write the specimen here (relative paths: in the output directory).");
    return b;
  }

  std::string
  bond_type_name(const BondType t)
  {
    switch (t)
      {
        case BondType::contact:
          return "contact";
        case BondType::flat_joint:
          return "flat joint";
        default:
          return "parallel";
      }
  }

  ParameterBlock
  bond_block(BondSettings &s, const BondDefaults &d)
  {
    using Entries = BondDefaults::Entries;
    ParameterBlock    b("Bonds");
    const std::string doc =
      "parallel: Potyondy-Cundall parallel bonds (force and moment); contact: "
      "PFC's contact bonds (force only: the linear contact spring held in "
      "tension and kept from slipping; modulus and stiffness ratio unused, "
      "strengths over the section 2 lambda min(R) t).";
    b.add_text("type",
               "parallel",
               Selection(d.flat_joint ? "parallel|contact|flat joint" : "parallel|contact"),
               d.flat_joint ?
                 doc + " flat joint: flat-jointed contacts (Potyondy 2012, REFERENCE.md 7.2): "
                       "an interface of length 2 lambda min(R) split into elements, each "
                       "bonded (tensile strength, cohesion and friction angle) or not "
                       "(compression and residual friction only); it replaces the contact "
                       "between its balls. Modulus (E*), stiffness ratio (k*), radius "
                       "multiplier and gap are the same entries." :
                 doc,
               [&s](const std::string &t) {
                 s.type = t == "contact"    ? BondType::contact :
                          t == "flat joint" ? BondType::flat_joint :
                                              BondType::parallel;
               });
    b.add("modulus",
          s.law.modulus,
          d.modulus,
          Double(),
          d.entries == Entries::one_strength ? "Ebar (Pa): kbar_n A = Ebar for equal balls (N/m)." :
                                               "Ebar_c (Pa)");
    b.add("stiffness ratio", s.law.stiffness_ratio, d.stiffness_ratio, Double(), "kbar_n/kbar_s");
    if (d.flat_joint && d.entries != Entries::one_strength)
      b.add("elements",
            s.joint.elements,
            "2",
            Integer(),
            "Flat joint: elements N of an interface, 1 to 8 (2 to 4 typical; PFC's fj_elem).");
    if (d.entries == Entries::one_strength)
      {
        // One strength for tension and shear: read as the tensile one, copied to the shear.
        b.add("strength mean",
              s.strengths.tensile_mean,
              d.strength_mean,
              Double(),
              "Tensile and shear strength, mean (Pa).");
        b.add("strength std", s.strengths.tensile_std, d.strength_std, Double(), "Pa");
        b.after_parse([&s] {
          s.strengths.shear_mean = s.strengths.tensile_mean;
          s.strengths.shear_std  = s.strengths.tensile_std;
        });
        b.add("seed", s.strengths.seed, d.seed, Integer(0), "");
      }
    if (d.entries == Entries::all)
      {
        b.add("radius multiplier", s.law.radius_multiplier, "1", Double(), "lambda");
        b.add("tensile strength mean",
              s.strengths.tensile_mean,
              d.tensile_strength_mean,
              Double(),
              "Pa");
        b.add(
          "tensile strength std", s.strengths.tensile_std, d.tensile_strength_std, Double(), "Pa");
        b.add("shear strength mean", s.strengths.shear_mean, d.shear_strength_mean, Double(), "Pa");
        b.add("shear strength std", s.strengths.shear_std, d.shear_strength_std, Double(), "Pa");
        b.add("gap", s.gap, d.gap, Double(), "Bonds join balls closer than R_a + R_b + gap (m).");
        b.add("seed", s.strengths.seed, d.seed, Integer(0), "");
        b.add("grain size",
              s.strengths.grains.size,
              "0",
              Double(),
              "Grains of a grain-based material (dem/bond/grains.h): the Voronoi cells of a "
              "jittered square grid of this side h (m), mean grain area h^2, drawn from "
              "Bonds/seed; a bond whose two ball centres lie in one grain has its strengths "
              "(means and std) times the grain strength factor. 0: no grains.");
        b.add("grain strength factor",
              s.strengths.grains.strength_factor,
              "1",
              Double(),
              "The strength of the bonds inside a grain over those across grain boundaries "
              "(> 0; 1e3 or more: grains that do not break).");
        b.after_parse([&s] { s.strengths.grains.seed = s.strengths.seed; });
        b.add("corrosion beta1",
              s.law.corrosion.beta_1,
              "0",
              Double(),
              "Parallel bonds and flat joints: stress corrosion (Potyondy 2007) in the creep "
              "steps. A parallel bond's radius shrinks, dRbar/dt = -beta1 exp(beta2 "
              "sigma/sigma_c) (dem/bond/parallel_bond.h); a flat-joint element's bonded "
              "length recedes from its tensile end at the same rate with the element's "
              "sigma_b (dem/bond/flat_joint.h); both while the tensile stress sigma exceeds "
              "the activation stress. beta1 (m/s); 0: none.");
        b.add("corrosion beta2", s.law.corrosion.beta_2, "0", Double(), "beta2 (-)");
        b.add("corrosion activation stress",
              s.law.corrosion.activation_stress,
              "0",
              Double(),
              "sigma_a (Pa): a bond (a flat-joint element) corrodes only while its tensile "
              "stress is above it.");
        if (d.flat_joint)
          {
            b.add("cohesion mean",
                  s.cohesion_mean,
                  d.cohesion_mean,
                  Double(),
                  "Flat joint: cohesion c_b of a bonded element, mean (Pa; PFC's fj_coh). "
                  "Its tensile strength sigma_b is the tensile strength mean and std.");
            b.add("cohesion std", s.cohesion_std, d.cohesion_std, Double(), "Pa");
            b.add_text("friction angle",
                       "0",
                       Double(),
                       "Flat joint: friction angle phi_b of a bonded element's shear strength "
                       "c_b + sigma_n tan(phi_b) (degrees, in [0, 90); PFC's fj_fa).",
                       [&s](const std::string &t) {
                         s.joint.friction_angle = std::stod(t) * M_PI / 180;
                       });
            b.add("residual friction",
                  s.joint.friction,
                  "0.5",
                  Double(),
                  "Flat joint: friction coefficient mu of a broken or slit element "
                  "(PFC's fj_fric).");
            b.add("slit fraction",
                  s.joint.slit_fraction,
                  "0",
                  Double(),
                  "Flat joint: probability that an element is installed unbonded, in [0, 1] "
                  "(Potyondy 2012's slit fraction).");
            b.add("gapped fraction",
                  s.joint.gapped_fraction,
                  "0",
                  Double(),
                  "Flat joint: probability phi_G that an interface is installed gapped, in "
                  "[0, 1] (the gapped interfaces of Potyondy's flat-jointed material): no "
                  "element bonded, open by the initial gap g_0 (Bonds/gap ratio); it carries "
                  "compression and friction once its faces have approached by g_0, never "
                  "tension, and leaves no crack.");
            b.add("viscous",
                  s.joint.viscosity.on,
                  "false",
                  Bool(),
                  "Flat joint: viscous elements (docs/creep.md, viscous flat joints). Each "
                  "element's normal spring k_n l and shear spring k_s l becomes the series "
                  "spring K_m of a chain of the contact law's shape (Contact/model kelvin or "
                  "burgers, required): K_k = K_m x K_k/K_m, C_k = K_k x C_k/K_k and, Burgers, "
                  "C_m = K_m x C_m/K_m, the ratios of Contact/Viscoelastic/Normal and Shear; its "
                  "creep displacement is uniform over the element and advances in the creep "
                  "steps only. Bonded elements creep in tension and compression, unbonded ones "
                  "under compression. false: elastic elements.");
            b.add("gap ratio",
                  s.joint.gap_ratio,
                  "0",
                  Double(),
                  "Flat joint: g_r, a gapped interface's initial gap g_0 = g_r min(R_a, R_b) "
                  "(PFC's fj_gap0 is g_0); not negative.");
            // The flat joints' shear strengths are the cohesion entries.
            b.after_parse([&s] {
              if (s.type == BondType::flat_joint)
                {
                  s.strengths.shear_mean = s.cohesion_mean;
                  s.strengths.shear_std  = s.cohesion_std;
                }
            });
          }
      }
    // Modulus, stiffness ratio and radius multiplier of the flat joints: the same entries.
    b.after_parse([&s] {
      s.joint.modulus           = s.law.modulus;
      s.joint.stiffness_ratio   = s.law.stiffness_ratio;
      s.joint.radius_multiplier = s.law.radius_multiplier;
      s.joint.corrosion         = s.law.corrosion;
    });
    return b;
  }

  void
  check_bond_settings(BondSettings &s, const dem::ContactModel &contact)
  {
    // Viscous flat joints: the chains' shape from the contact law's (the same shape for every
    // chain of the assembly).
    if (s.joint.viscosity.on)
      {
        if (s.type != BondType::flat_joint)
          throw InputError("Bonds/viscous: viscous bonds are implemented for flat joints only "
                           "(Bonds/type = flat joint)");
        std::visit(
          [&](const auto &law) {
            using Law = std::decay_t<decltype(law)>;
            if constexpr (std::is_same_v<Law, dem::LinearLaw>)
              throw InputError("Bonds/viscous: needs a viscoelastic contact law for the chains' "
                               "shape (Contact/model = kelvin or burgers), got linear");
            else
              {
                auto shape = [](const dem::ViscoelasticUnit &u) {
                  dem::FlatJointLaw::ChainShape c;
                  c.kk_over_km  = u.kk / u.km;
                  c.retardation = u.ck / u.kk;
                  c.inv_maxwell = u.inv_cm * u.km; // K_m/C_m
                  return c;
                };
                s.joint.viscosity.normal = shape(law.normal);
                s.joint.viscosity.shear  = shape(law.shear);
              }
          },
          contact);
      }
    check_bond_settings(static_cast<const BondSettings &>(s));
  }

  void
  check_bond_settings(const BondSettings &s)
  {
    switch (s.type)
      {
        case BondType::flat_joint:
          require_non_negative("Bonds/cohesion mean", s.cohesion_mean);
          require_non_negative("Bonds/cohesion std", s.cohesion_std);
          dem::check_bond_settings(s.joint, s.strengths, s.gap);
          break;
        default:
          dem::check_bond_settings(s.law, s.strengths, s.gap, s.contact());
      }
    require_non_negative("Bonds/corrosion beta1", s.law.corrosion.beta_1);
    require_non_negative("Bonds/corrosion beta2", s.law.corrosion.beta_2);
    require_non_negative("Bonds/corrosion activation stress", s.law.corrosion.activation_stress);
    if (s.law.corrosion.beta_1 > 0 && s.type != BondType::parallel &&
        s.type != BondType::flat_joint)
      throw InputError("Bonds/corrosion beta1: stress corrosion is implemented for parallel "
                       "bonds and flat joints only (Bonds/type = parallel or flat joint)");
  }

  long
  install_bonds(dem::Simulation          &sim,
                const BondSettings       &s,
                const dem::BondStrengths &strengths,
                const double              gap)
  {
    switch (s.type)
      {
        case BondType::flat_joint:
          return sim.install_bonds(s.joint, strengths, gap);
        default:
          return sim.install_bonds(s.law, strengths, gap, s.contact());
      }
  }

  std::string
  format_default(double v)
  {
    char       buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
  }

  void
  declare_dem_parameters(dealii::ParameterHandler &prm, const DemDefaults &d)
  {
    DemConfig   c;
    LawSettings laws[2];
    std::string gravity;
    for (const auto &b : dem_blocks(c, laws, gravity, d))
      b.declare(prm);
  }

  DemConfig
  parse_dem_parameters(dealii::ParameterHandler &prm)
  {
    DemConfig   c;
    LawSettings laws[2];
    std::string gravity;
    for (const auto &b : dem_blocks(c, laws, gravity, {}))
      b.parse(prm);
    // Wall contact takes the model of Contact.
    const std::string &model = laws[0].model;
    c.ball_law               = make_law(laws[0], "Contact", model);
    c.genesis_law            = make_law(laws[0], "Contact", "linear");
    c.wall_law               = make_law(laws[1], "Wall contact", model);
    c.genesis_wall_law       = make_law(laws[1], "Wall contact", "linear");
    c.sim.gravity            = parse_vec2("Body force/gravity", gravity);
    require_positive("Time stepping/guard fraction", c.sim.guard_fraction);
    require_non_negative("Time stepping/impact fraction", c.sim.impact_fraction);
    require_positive("Time stepping/overlap guard", c.sim.overlap_guard);
    require_non_negative("Output/progress interval", c.progress_interval_s);
    return c;
  }

  double
  warn_stiff_viscoelastic(const dem::Simulation &sim, const DemConfig &config, std::ostream &err)
  {
    const double dt    = sim.time_step();
    double       worst = 0;
    const char  *where = "";
    auto         check = [&](const dem::ContactModel &model, const char *name) {
      std::visit(
        [&](const auto &law) {
          using Law = std::decay_t<decltype(law)>;
          if constexpr (!std::is_same_v<Law, dem::LinearLaw>)
            if (law.integrator == dem::ViscoelasticIntegrator::trapezoidal)
              for (const auto *unit : {&law.normal, &law.shear})
                if (dt / unit->tau() > worst)
                  {
                    worst = dt / unit->tau();
                    where = name;
                  }
        },
        model);
    };
    check(config.ball_law, "Contact");
    check(config.wall_law, "Wall contact");
    if (worst > 1 && dealii::Utilities::MPI::this_mpi_process(sim.comm()) == 0)
      {
        std::ostringstream line;
        line.precision(3);
        line << "warning: " << where << "/Viscoelastic: dt/tau = " << worst
             << " > 1 with the trapezoidal integrator (time step " << dt
             << " s): its fast mode flips sign every step and barely decays (REFERENCE.md 2.1); "
                "use integrator = exponential\n";
        err << line.str() << std::flush;
      }
    return worst;
  }
} // namespace cairn
