#pragma once

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dem/simulation.h"

namespace cairn
{
  /// A CSV history written by rank 0, one flushed row at a time (readable if the run dies).
  /// A write that fails (full disk) throws a one-line error naming the file.
  class CsvWriter
  {
  public:
    CsvWriter(const std::filesystem::path    &path,
              const std::vector<std::string> &columns,
              MPI_Comm                        comm);
    /// Continues a file of a resumed run: cut to `bytes` (its length at the checkpoint), then
    /// appended to, so that it ends equal to an uninterrupted run's.
    CsvWriter(const std::filesystem::path &path, MPI_Comm comm, std::uint64_t bytes);
    void
    row(const std::vector<double> &values);
    /// Bytes written so far (rank 0; 0 elsewhere): what a checkpoint records.
    std::uint64_t
    bytes();

  private:
    void
                          check();
    std::filesystem::path path_;
    std::ofstream         out_;
    bool                  active_;
    std::size_t           n_;
  };

  /// Flushes `out` and throws a one-line error naming `path` if any write to it failed (a
  /// full disk, a closed pipe): output writes are never silently lost.
  void
  check_written(std::ostream &out, const std::filesystem::path &path);

  /// balls.csv: id, x, y, vx, vy, omega, theta, radius at full precision (%.17g), sorted by id
  /// (rank 0), for bitwise comparisons of runs (tests/regression/compare_balls.py).
  void
  write_balls_csv(const std::filesystem::path &path, const std::vector<dem::Balls::Record> &balls);

  /// One curve of an SVG plot.
  struct PlotSeries
  {
    std::string         label;
    std::vector<double> x, y;
    bool                markers = false; ///< points instead of a line
    bool                dashed  = false;
  };

  /// Axes of an SVG plot.
  struct PlotAxes
  {
    std::string title, xlabel, ylabel;
    bool        log_x = false, log_y = false;
  };

  /// Writes a line plot as a self-contained SVG file (no plotting library needed).
  void
  write_svg_plot(const std::filesystem::path   &path,
                 const PlotAxes                &axes,
                 const std::vector<PlotSeries> &series);

  /// cracks.csv: one row per broken bond (step, time, position, angle, length, mode, balls).
  void
  write_cracks_csv(const std::filesystem::path &path, const std::vector<dem::Crack> &cracks);

  /**
   * @brief A crack map as SVG: ball outlines in grey, each crack a segment perpendicular to the
   * line of centres, length the mean radius, red for tension and blue for shear (the seed's
   * Fig. 4). `lo`, `hi` bound the drawing: balls and cracks outside it are left out (a
   * close-up's file holds only what it shows). `overlay`: SVG elements in the model's
   * coordinates (m) drawn over the cracks, e.g. the measuring sectors of the tunnel.
   */
  void
  write_crack_map(const std::filesystem::path           &path,
                  const std::string                     &title,
                  const std::vector<dem::Balls::Record> &balls,
                  const std::vector<dem::Crack>         &cracks,
                  const dem::Vec2                       &lo,
                  const dem::Vec2                       &hi,
                  const std::string                     &overlay = "");

  /**
   * @brief ParaView output of the balls: `balls_NNNNN.vtu` files and a `balls.pvd` series
   * (time stamps), written by rank 0 from the gathered balls.
   */
  class BallVtkSeries
  {
  public:
    BallVtkSeries(const std::filesystem::path &dir, MPI_Comm comm);
    void
    write(const dem::Simulation &sim);
    /// The snapshots so far (time, file name): what a checkpoint records.
    const std::vector<std::pair<double, std::string>> &
    entries() const
    {
      return entries_;
    }
    void
    restore_entries(const std::vector<std::pair<double, std::string>> &e)
    {
      entries_ = e;
    }

  private:
    std::filesystem::path                       dir_;
    MPI_Comm                                    comm_;
    std::vector<std::pair<double, std::string>> entries_;
  };

  /**
   * @brief ParaView output of a bonded assembly, two series next to `balls.pvd`:
   * `bonds.pvd` (`bonds_NNNNN.vtu`: one line cell per bond between the two ball centres, cell
   * data normal_force, shear_force, moment and intact; bonds broken so far are included with
   * intact = 0 and zero forces) and `cracks.pvd` (`cracks_NNNNN.vtu`: one line segment per
   * crack, centred on the contact point, perpendicular to the line of centres, with cell data
   * mode (1 tension, 2 shear), step and the two ball ids). Written by rank 0; bonds across a
   * periodic face are drawn between the stored positions.
   */
  class BondVtkSeries
  {
  public:
    BondVtkSeries(const std::filesystem::path &dir, MPI_Comm comm);
    void
    write(const dem::Simulation &sim);

  private:
    std::filesystem::path                       dir_;
    MPI_Comm                                    comm_;
    std::vector<std::pair<double, std::string>> bonds_, cracks_;
  };

  /**
   * @brief The progress line of long runs, printed by rank 0 at most every `interval` seconds:
   * step, simulated time, unbalanced-force ratio, steps per second, time left.
   */
  class Progress
  {
  public:
    Progress(MPI_Comm comm, double interval_s);
    /// `fraction` in [0, 1] of the run done, or negative if unknown; `phase`, if given, opens
    /// the line (e.g. the genesis step under way).
    void
    update(const dem::Simulation &sim, double fraction, const char *phase = nullptr);

  private:
    bool                                  active_;
    double                                interval_;
    std::chrono::steady_clock::time_point start_, last_;
    std::uint64_t                         last_step_ = 0;
  };

  /// Peak resident memory of this process (bytes); the maximum over ranks.
  double
  peak_memory_bytes(MPI_Comm comm);
  /// Current resident memory of this process (bytes); the maximum over ranks.
  double
  current_memory_bytes(MPI_Comm comm);
} // namespace cairn
