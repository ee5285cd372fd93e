#pragma once

#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

#include "dem/serialize.h"
#include "dem/simulation.h"

namespace cairn::dem
{
  /// The PFC specimen-genesis procedure's settings (Potyondy & Cundall 2004, section 2.2).
  struct SpecimenParameters
  {
    double width = 0.0317, height = 0.0634; ///< container (m)
    double rmin = 0.27e-3, rmax = 0.45e-3;  ///< radii uniform in [rmin, rmax] (m)
    double density          = 2630;         ///< kg/m^3
    double porosity         = 0.16;         ///< target 2D porosity of the container
    double isotropic_stress = 0.1e6;        ///< installed by the radius servo (Pa)
    double stress_tolerance = 0.05;         ///< relative, on the mean stress
    double ratio_tolerance  = 5e-3;         ///< unbalanced-force ratio at the end
    int    min_contacts     = 3;            ///< balls with fewer are floaters
    /// Floaters still floating after the growth rounds: removed (false), or kept and, once the
    /// stress is installed, each moved to the centre of its cage and grown until it touches
    /// it (true; no holes, the porosity of the jammed packing; see make_specimen).
    bool          keep_floaters = false;
    std::uint64_t seed          = 1;
    std::uint64_t max_steps     = 400000;
    /// The parameters that set the container's width and height, as its errors name them (the
    /// tunnel's and the lab's periodic cell: both Specimen/cell size).
    std::string width_parameter  = "Specimen/width";
    std::string height_parameter = "Specimen/height";
  };

  /// A packed specimen: balls at rest in the box [lo, hi] that the walls enclose.
  struct Specimen
  {
    std::vector<Balls::Record> balls;
    Vec2                       lo = Vec2::Zero(), hi = Vec2::Zero();
    long                       floaters_removed = 0;
    long                       floaters_grown   = 0; ///< kept and grown to touch (keep_floaters)
    double                     porosity         = 0; ///< of the box
    /// Of the central 80 % of the box (PFC's measurement region: without the looser layer
    /// along the walls).
    double        interior_porosity = 0;
    std::uint64_t steps             = 0;
    /// Pa, at the end of the genesis: the mean wall stress (walled) or the cell's Love-Weber
    /// mean stress (periodic); 0 for a loaded specimen.
    double mean_stress = 0;
  };

  /**
   * @brief Checkpoints of a genesis in progress (make_specimen, make_periodic_specimen).
   *
   * The genesis' safe points are the ends of its chunks of steps: each expansion stage and
   * dissipation chunk, each chunk of the stress servo, of a floater round and of the settling
   * (relaxations and quasi-static unloading). At each one it calls `safe_point` with its
   * simulation and a writer of its own state (where it is, the loop counters, the servo's
   * gain and pressure history, the floaters' initial radii, the random stream, the floaters
   * removed); the caller writes a checkpoint if one is due and may throw to stop the run after
   * it. Collective: every rank passes the same safe points. To resume, `saved` holds those
   * bytes and `restore` fills the genesis' simulation (its walls added) from the checkpoint in
   * place of placing the balls and Simulation::setup(); the genesis then continues from that
   * safe point and returns the specimen an uninterrupted genesis returns, bit for bit.
   */
  struct GenesisCheckpoints
  {
    using StateWriter = std::function<void(ByteWriter &)>;
    std::function<void(const Simulation &, const StateWriter &)> safe_point;
    std::vector<char>                                            saved; ///< empty: a fresh genesis
    std::function<void(Simulation &)>                            restore;
  };

  /**
   * @brief Makes a specimen the PFC way: balls at half their radii at random positions in the
   * container (radii scaled to fill exactly 1 - porosity of it), radius expansion, the
   * isotropic stress installed by scaling the radii with the walls fixed (servo on the mean
   * wall stress), floaters grown into their cages, those left removed, the stress installed
   * again (where the servo cannot hold it, on a packing at rest: jammed by growth, unloaded to
   * the target; RadiusServo in genesis.cc); with prm.keep_floaters the last floaters are kept
   * instead and, after the stress, grown at rest until each touches its cage (a radius change
   * of the final packing that moves no other ball, so the installed stress stays; the bonds
   * then join them to their cage). Friction is off during genesis (a denser packing);
   * the laws' other constants are used as given. The box is the container. Every rank returns
   * the same specimen. `progress` is called between chunks of steps. std::runtime_error if the
   * stress cannot be installed within the steps allowed (Specimen/maximum steps).
   * `checkpoints` (optional): its safe points and resumption (GenesisCheckpoints).
   */
  Specimen
  make_specimen(MPI_Comm                                                     comm,
                const SpecimenParameters                                    &prm,
                SimulationParameters                                         sim_prm,
                ContactModel                                                 ball_law,
                ContactModel                                                 wall_law,
                const std::function<void(const Simulation &, const char *)> &progress,
                const GenesisCheckpoints                                    *checkpoints = nullptr);

  /**
   * @brief Makes a doubly periodic cell of prm.width x prm.height the PFC way, without walls:
   * balls at half their radii at random non-overlapping positions (minimum image), radius
   * expansion to the target porosity, the isotropic stress installed by scaling every radius
   * (a servo on the Love-Weber mean stress of the cell), floaters grown or removed as in
   * make_specimen. Frictionless during genesis. Returns balls in [lo, hi) with the box = the
   * cell; tile_specimen copies it into specimens of any size without seams. Every rank
   * returns the same cell. `checkpoints` as for make_specimen.
   */
  Specimen
  make_periodic_specimen(MPI_Comm                                                     comm,
                         const SpecimenParameters                                    &prm,
                         SimulationParameters                                         sim_prm,
                         ContactModel                                                 ball_law,
                         const std::function<void(const Simulation &, const char *)> &progress,
                         const GenesisCheckpoints *checkpoints = nullptr);

  /**
   * @brief Copies of a periodic cell (make_periodic_specimen) side by side to cover [lo, hi]:
   * the balls whose centre lies in [lo, hi) (half-open) and for which keep(centre) is true
   * (an empty function keeps all). Ids are 0..n-1, numbered by cell copy (rows of copies
   * bottom to top, each left to right) and then by the id in the cell. The contacts between
   * copies are exactly the cell's periodic-image contacts, so the packing has no seams.
   */
  std::vector<Balls::Record>
  tile_specimen(const Specimen                          &cell,
                const Vec2                              &lo,
                const Vec2                              &hi,
                const std::function<bool(const Vec2 &)> &keep);

  /// Writes the specimen as CSV (rank 0): header lines with the box, then id,x,y,radius,mass.
  void
  save_specimen(const std::string &path, const Specimen &s, MPI_Comm comm);
  /// Reads a specimen written by save_specimen (every rank); InputError if missing or bad.
  Specimen
  load_specimen(const std::string &path);

  /// Void fraction of the region [lo, hi] (balls cut by its edges count in part), sampled on a
  /// 400 x 400 grid of points: within about 1e-3 of the exact area fraction.
  double
  porosity_in(const std::vector<Balls::Record> &balls, const Vec2 &lo, const Vec2 &hi);
  /// 2D porosity of balls in a box: 1 - sum(pi R^2) / area.
  double
  porosity(const std::vector<Balls::Record> &balls, const Vec2 &lo, const Vec2 &hi);
} // namespace cairn::dem
