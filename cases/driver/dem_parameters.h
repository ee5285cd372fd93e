#pragma once

#include <deal.II/base/parameter_handler.h>

#include <ostream>
#include <string>

#include "dem/bond/flat_joint.h"
#include "dem/bond/parallel_bond.h"
#include "dem/contact/models.h"
#include "dem/lab/genesis.h"
#include "dem/simulation.h"
#include "parameter_block.h"

namespace cairn
{
  /// A scene's defaults for the engine parameters that every DEM scene has.
  struct DemDefaults
  {
    std::string model            = "linear";
    double      normal_stiffness = 1e8;
    double      shear_stiffness  = 1e8;
    double      friction         = 0.5;
    double      kelvin_km        = 1e8; ///< seed Table 2
    double      kelvin_kk        = 1e8; ///< seed Table 2
    double      kelvin_ck        = 1e7; ///< not in the seed; tau = C_k/(K_m+K_k) = 0.05 s
    double      local_damping    = 0.7;
    std::string gravity          = "0, 0";
    double      time_step        = 0.0;
    double      safety_factor    = 0.8;
  };

  /// The seed paper's Table 2 (Wang et al. 2009): E_c = 20 GPa (k_n = t E_c = 2e10 N/m),
  /// k_n/k_s = 1, friction 0.5, PFC's local damping 0.7; Kelvin springs K_m = K_k = 1e8 N/m.
  inline DemDefaults
  seed_table2_defaults()
  {
    DemDefaults d;
    d.normal_stiffness = 2e10;
    d.shear_stiffness  = 2e10;
    d.friction         = 0.5;
    d.local_damping    = 0.7;
    d.kelvin_km        = 1e8;
    d.kelvin_kk        = 1e8;
    return d;
  }

  /// The engine settings read from the parameter file.
  struct DemConfig
  {
    dem::SimulationParameters sim;
    dem::ContactModel         ball_law;
    dem::ContactModel         wall_law;
    /// The linear law of the same Contact stiffness and friction, whatever the model: scenes
    /// that make a packing for several models make it with this one (the same specimen).
    dem::ContactModel genesis_law;
    dem::ContactModel genesis_wall_law;          ///< the same for the walls
    double            progress_interval_s = 2.0; ///< wall seconds between progress lines
    unsigned int      vtk_interval        = 0;   ///< steps between ParaView snapshots
    unsigned int      history_interval    = 100; ///< steps between CSV history rows
  };

  /// A default as ParameterHandler shows and parses it: the shortest text that reads back as
  /// the same double (2e+10, 0.7, 2.5e-06). std::to_string's fixed six decimals printed
  /// 20000000000.000000 and turn a default below 5e-7 into 0.
  std::string
  format_default(double v);

  /**
   * @brief Declares the subsections "Contact", "Wall contact", "Damping", "Body force",
   * "Time stepping", "Contact detection" and "Output" with the scene's defaults.
   */
  void
  declare_dem_parameters(dealii::ParameterHandler &prm, const DemDefaults &defaults = {});

  /// Reads them back and checks every value (InputError naming the parameter).
  DemConfig
  parse_dem_parameters(dealii::ParameterHandler &prm);

  /**
   * @brief Flags a viscoelastic law updated by the trapezoidal integrator at a step much
   * longer than its relaxation time: one line "warning: Contact/Viscoelastic: dt/tau = ... > 1
   * ..." on `err` (rank 0) if dt/tau > 1 for any chain of the ball or wall law. Call after
   * Simulation::setup(). Returns the largest dt/tau of the trapezoidal chains (0 if none).
   */
  double
  warn_stiff_viscoelastic(const dem::Simulation &sim, const DemConfig &config, std::ostream &err);

  /// The subsection Specimen: a bonded-particle specimen made by genesis or loaded from a file.
  struct SpecimenSettings
  {
    dem::SpecimenParameters genesis;             ///< the box, the balls, the genesis' criteria
    std::string             container = "walls"; ///< Specimen/genesis: walls | periodic
    double                  cell_size = 0;       ///< of the periodic cell; 0 = the width
    std::string             load_from, save_to;  ///< specimen files; empty = none
  };

  /// A scene's defaults for the Specimen entries, and which of them it has; these are the
  /// lab's, the Lac du Bonnet granite specimen of Potyondy & Cundall (2004), REFERENCE.md 5.
  struct SpecimenDefaults
  {
    enum class Entries
    {
      specimen,  ///< a specimen of its own width and height: walled or periodic genesis, files
      tiled_cell ///< a square periodic cell of side `cell size`, tiled over a scene's zone
    };
    Entries     entries = Entries::specimen;
    std::string width = "0.0317", height = "0.0634";
    std::string minimum_radius = "0.27e-3", maximum_radius = "0.4482e-3";
    std::string radius_note = "R_max/R_min = 1.66"; ///< on the default radii, in the doc
    std::string density = "2630", porosity = "0.16", isotropic_stress = "0.1e6";
    std::string seed = "1", maximum_steps = "400000", floaters = "remove";
    std::string cell_size = "0";
  };

  /// The Specimen entries, read into `s` (the block keeps a reference to it). A scene builds
  /// the block with the same defaults to declare and to parse.
  ParameterBlock
  specimen_block(SpecimenSettings &s, const SpecimenDefaults &d = {});

  /// Bonds/type, resolved at parse time.
  enum class BondType
  {
    parallel,  ///< Potyondy-Cundall parallel bonds (ParallelBondLaw)
    contact,   ///< PFC's contact bonds (ContactBondLaw)
    flat_joint ///< flat-jointed contacts (FlatJointLaw, Potyondy 2012)
  };

  /// The text of Bonds/type for `t` (as in the parameter file and summary.json).
  std::string
  bond_type_name(BondType t);

  /// The subsection Bonds: the bond model, its stiffness and its strengths.
  struct BondSettings
  {
    BondType type = BondType::parallel;
    /// Parallel bonds; contact bonds take its radius multiplier only.
    dem::ParallelBondLaw law;
    /// Flat joints: modulus, stiffness ratio and radius multiplier are the same entries as
    /// the parallel bond's (copied from `law` after parsing), the rest their own.
    dem::FlatJointLaw joint;
    /// Parallel and contact bonds: tensile and shear strengths. Flat joints: tensile = sigma_b
    /// and shear = the cohesion c_b of the bonded elements (Bonds/cohesion mean, std).
    dem::BondStrengths strengths;
    double             gap = 0; ///< bonds join balls closer than R_a + R_b + gap (m)
    /// Bonds/cohesion mean, std as read (Pa): the flat joints' shear strengths.
    double cohesion_mean = 0, cohesion_std = 0;

    bool
    contact() const
    {
      return type == BondType::contact;
    }
  };

  /// A scene's defaults for the Bonds entries, and which of them it has; these are the lab's
  /// (Lac du Bonnet, REFERENCE.md 5).
  struct BondDefaults
  {
    enum class Entries
    {
      stiffness,    ///< type, modulus, stiffness ratio, elements (elastic lattices)
      one_strength, ///< type, modulus, stiffness ratio, one strength for tension and shear
                    ///< (mean, std) and its seed
      all           ///< those of stiffness, radius multiplier, tensile and shear strengths,
                    ///< the flat joints' cohesion, friction angle, residual friction and slit
                    ///< fraction, gap, seed
    };
    Entries entries = Entries::all;
    /// Whether Bonds/type offers flat joints (a scene that installs them through
    /// install_bonds(sim, settings, ...)).
    bool        flat_joint            = true;
    std::string modulus               = "62e9";
    std::string stiffness_ratio       = "2.5";
    std::string tensile_strength_mean = "157e6", tensile_strength_std = "36e6";
    std::string shear_strength_mean = "157e6", shear_strength_std = "36e6";
    std::string cohesion_mean = "157e6", cohesion_std = "36e6";
    std::string strength_mean = "157e6", strength_std = "36e6"; ///< Entries::one_strength
    std::string gap = "1e-6", seed = "11";
  };

  /// The Bonds entries, read into `s` (the block keeps a reference to it). A scene builds the
  /// block with the same defaults to declare and to parse: `d.entries` says which exist.
  ParameterBlock
  bond_block(BondSettings &s, const BondDefaults &d = {});

  /// One-line InputError naming the Bonds/ parameter for settings the bond type cannot use
  /// (dem::check_bond_settings of its law, and the flat joints' cohesion).
  void
  check_bond_settings(const BondSettings &s);
  /// The same, and the viscous flat joints' chains (Bonds/viscous) of the contact law's
  /// shape (InputError if it has none: a linear law, or bonds that are not flat joints).
  void
  check_bond_settings(BondSettings &s, const dem::ContactModel &contact);

  /// Installs the bonds of `s.type` (strengths and gap as given, for scenes that override
  /// them) between the balls closer than R_a + R_b + gap; returns their number (all ranks).
  long
  install_bonds(dem::Simulation          &sim,
                const BondSettings       &s,
                const dem::BondStrengths &strengths,
                double                    gap);
  /// The same with the strengths and gap of `s`.
  inline long
  install_bonds(dem::Simulation &sim, const BondSettings &s)
  {
    return install_bonds(sim, s, s.strengths, s.gap);
  }

  /// Reads "a, b" into a 2-vector; InputError naming `name` otherwise.
  dem::Vec2
  parse_vec2(const std::string &name, const std::string &text);
} // namespace cairn
