#pragma once

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/lab/genesis.h"
#include "dem/serialize.h"
#include "dem/simulation.h"
#include "parameter_block.h"

namespace cairn
{
  /// The run stopped on SIGTERM or SIGINT after writing a checkpoint (exit code 3).
  class Interrupted : public std::runtime_error
  {
  public:
    explicit Interrupted(const std::string &what)
      : std::runtime_error(what)
    {}
  };

  /// Exit code of a run stopped by a signal after its final checkpoint.
  constexpr int exit_interrupted = 3;

  /// How often a resumable scene writes checkpoints (the `Checkpoint` subsection).
  struct CheckpointSettings
  {
    std::uint64_t interval_steps   = 0; ///< 0 = not by steps
    double        interval_minutes = 0; ///< 0 = not by wall time
  };

  /// The Checkpoint entries, read into `s` (the block keeps a reference to it); the driver
  /// declares them for every resumable scene.
  ParameterBlock
  checkpoint_block(CheckpointSettings &s);

  /**
   * @brief Checkpoints of a resumable scene: `DIR/checkpoint/checkpoint.bin`, the one
   * before it `checkpoint.1.bin`.
   *
   * A file holds a header (magic "CAIRNCKP", version, rank count, step, scene, the parameters
   * of the run, the git revision of the build that wrote it, the phase of the scene: "" for
   * its main loop, "genesis" for its specimen genesis, a scene's own name for another of its
   * phases, e.g. the tunnel's "in-situ" set-up), the scene's own state (bytes the
   * scene writes: its loop variables, histories, the byte length of its CSV files...), the DEM
   * state (Simulation::write_checkpoint) and an FNV-1a checksum. Rank 0 writes it to
   * `checkpoint.bin.tmp`, fsyncs, renames the previous one to `checkpoint.1.bin` and the new
   * one into place: a crash while writing leaves the last good checkpoint. A scene calls
   * safe_point() where its state is complete (between cycles, after its outputs for the step are
   * written); resuming reads the scene state first (scene_state()), then the simulation (restore(),
   * instead of Simulation::setup()).
   *
   * A scene with more than one engine (the coupled tunnel) writes its own state in the scene
   * bytes: the stage index, and whatever of the far field cannot be recomputed.
   */
  class Checkpointer
  {
  public:
    /// Writes the scene's own state (called on every rank; rank 0's bytes are kept).
    using SceneState = std::function<void(dem::ByteWriter &)>;

    /// `resume_from` empty: a fresh run. Otherwise the checkpoint is read (rank 0) and checked
    /// against the scene name, the rank count and the parameters (InputError if they differ;
    /// the entries in `reading` may differ, and a line says so). A checkpoint written by
    /// another revision of cairn is resumed with a warning line.
    Checkpointer(MPI_Comm                        comm,
                 const std::filesystem::path    &output_dir,
                 const CheckpointSettings       &settings,
                 const std::string              &scene,
                 const std::string              &parameters,
                 const std::filesystem::path    &resume_from,
                 const std::vector<std::string> &reading = {});

    bool
    resuming() const
    {
      return resuming_;
    }
    /// Step of the checkpoint resumed from.
    std::uint64_t
    resumed_step() const
    {
      return resumed_step_;
    }
    /// The phase of the checkpoint resumed from ("", "genesis" or a scene's own).
    const std::string &
    resumed_phase() const
    {
      return resumed_phase_;
    }
    /// Resuming a checkpoint written in the main loop of the scene (not in its genesis).
    bool
    resuming_main() const
    {
      return resuming_ && resumed_phase_.empty();
    }

    /**
     * The phase the next checkpoints belong to (written in their header): "genesis" for a
     * specimen genesis, "" for the scene's main loop, a scene's own name for its other
     * phases. The interval of steps starts again with a new phase (a genesis has a
     * simulation of its own, whose steps count from 0).
     */
    void
    begin_phase(const std::string &phase);
    /// The scene's own bytes of the checkpoint (the same on every rank).
    dem::ByteReader
    scene_state() const
    {
      return dem::ByteReader(scene_bytes_);
    }
    const std::vector<char> &
    scene_bytes() const
    {
      return scene_bytes_;
    }
    /// Restores the simulation (instead of setup()); the scene adds the same walls first.
    void
    restore(dem::Simulation &sim);

    /**
     * At a safe point of a scene's loop: writes a checkpoint if one is due (interval of steps
     * or minutes since the last one, or a SIGTERM/SIGINT received); after a signal, throws
     * Interrupted once the checkpoint is written. Collective (one small reduction).
     * `scene_state` is called only when a checkpoint is written.
     */
    void
    safe_point(const dem::Simulation &sim, const SceneState &scene_state);
    bool
    stop_requested() const
    {
      return stop_requested_;
    }
    /// Writes a checkpoint now (collective).
    void
    write(const dem::Simulation &sim, const SceneState &scene_state);
    /// True if a checkpoint is due at this step (collective, the same answer on every rank).
    bool
    due(const dem::Simulation &sim);

    std::filesystem::path
    latest() const
    {
      return dir_ / "checkpoint.bin";
    }
    std::size_t
    last_size() const
    {
      return last_size_;
    }
    int
    written() const
    {
      return written_;
    }

    /// Installs the SIGTERM/SIGINT handler that requests a final checkpoint at the next safe
    /// point (done by the constructor: from the start of a run).
    static void
    install_signal_handlers();

  private:
    MPI_Comm                              comm_;
    int                                   rank_ = 0;
    std::filesystem::path                 dir_;
    CheckpointSettings                    settings_;
    std::string                           scene_, parameters_;
    std::string                           phase_, resumed_phase_;
    bool                                  resuming_     = false;
    std::uint64_t                         resumed_step_ = 0;
    std::vector<char>                     scene_bytes_, sim_bytes_;
    std::uint64_t                         last_step_ = 0;
    std::chrono::steady_clock::time_point last_time_;
    std::size_t                           last_size_      = 0;
    int                                   written_        = 0;
    bool                                  stop_requested_ = false;
  };

  /**
   * @brief A specimen genesis' checkpoints through `checkpoint` (null: none): its safe points
   * go to Checkpointer::safe_point with the genesis' state as the scene bytes, in the phase
   * "genesis" (begun here); resuming a genesis checkpoint, the genesis continues from it.
   * After the genesis the scene calls `checkpoint->begin_phase("")`.
   */
  dem::GenesisCheckpoints
  genesis_checkpoints(Checkpointer *checkpoint);

  /// The parameters (ShortPRM text) with the `Checkpoint` subsection and the entries named in
  /// `reading` ("Subsection/entry", Scene::reading_parameters()) left out: what must be equal
  /// between a run and its resumption. The values of the `reading` entries go to
  /// `reading_values` if given.
  std::string
  resume_parameters(const std::string                  &short_prm,
                    const std::vector<std::string>     &reading,
                    std::map<std::string, std::string> *reading_values = nullptr);
} // namespace cairn
