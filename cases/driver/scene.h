#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>

#include <mpi.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "summary.h"

namespace cairn
{
  class Checkpointer;

  /// What the driver hands a scene when it runs.
  struct RunContext
  {
    MPI_Comm                    comm;
    std::filesystem::path       output_dir; ///< exists and is writable
    dealii::ConditionalOStream &pcout;      ///< prints on rank 0 only
    /// Checkpoints of a resumable scene (see Scene::resumable()); null for the others.
    Checkpointer *checkpoint = nullptr;
  };

  /**
   * @brief A runnable scene: declares its parameters, reads them, runs.
   *
   * The driver calls declare_parameters() on a ParameterHandler that already has the top-level
   * entry `scene`, parses the case file and the `--set` overrides, then parse_parameters() and
   * run(). parse_parameters() checks every value a user can get wrong and throws
   * cairn::InputError (or std::invalid_argument) with a one-line message that starts with the
   * parameter path, e.g. "Contact/normal stiffness: must be positive, got -1".
   * run() writes its files into ctx.output_dir and its key results into `summary`; the driver
   * adds the parameters, timing, ranks and revision and writes summary.json.
   */
  class Scene
  {
  public:
    virtual ~Scene() = default;
    virtual void
    declare_parameters(dealii::ParameterHandler &prm) = 0;
    virtual void
    parse_parameters(dealii::ParameterHandler &prm) = 0;
    virtual void
    run(const RunContext &ctx, Summary &summary) = 0;
    /// A resumable scene gets the `Checkpoint` parameters, calls ctx.checkpoint->safe_point()
    /// in its loop and, when ctx.checkpoint->resuming(), restores its state instead of
    /// building it (cases/driver/checkpoint.h).
    virtual bool
    resumable() const
    {
      return false;
    }
    /// Entries ("Subsection/entry") that only change how a resumable scene reads its results
    /// at the end, not the state a checkpoint holds: a resumed run may set them differently
    /// (a finished run resumed from its last checkpoint re-reads its results in seconds).
    virtual std::vector<std::string>
    reading_parameters() const
    {
      return {};
    }
  };

  struct SceneInfo
  {
    std::string name;
    std::string description;
    std::unique_ptr<Scene> (*make)();
  };

  /// All scenes linked into the program, sorted by name. Each scene's file registers itself
  /// with a SceneRegistration; there is no list to edit.
  const std::vector<SceneInfo> &
  scene_registry();

  /**
   * @brief Adds a scene to scene_registry() when the program starts: one object per scene
   * file, at namespace scope,
   *
   *     const SceneRegistration registration("lab", "bonded specimen: ...", make_scene<LabScene>);
   *
   * The scenes are linked as object files (cases/CMakeLists.txt), so that no registration is
   * dropped for being unreferenced.
   */
  class SceneRegistration
  {
  public:
    SceneRegistration(std::string name, std::string description, std::unique_ptr<Scene> (*make)());
  };

  /// The factory of a SceneRegistration.
  template <typename SceneType>
  std::unique_ptr<Scene>
  make_scene()
  {
    return std::make_unique<SceneType>();
  }
} // namespace cairn
