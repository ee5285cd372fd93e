#include "scene.h"

#include <algorithm>
#include <stdexcept>

namespace cairn
{
  namespace
  {
    /// The registrations, filled while the program starts (a function's static: it exists
    /// before the first registration whatever the order the scene files are initialized in).
    std::vector<SceneInfo> &
    registrations()
    {
      static std::vector<SceneInfo> scenes;
      return scenes;
    }
  } // namespace

  SceneRegistration::SceneRegistration(std::string name,
                                       std::string description,
                                       std::unique_ptr<Scene> (*make)())
  {
    auto &scenes = registrations();
    for (const auto &s : scenes)
      if (s.name == name)
        throw std::logic_error("scene " + name + " registered twice");
    scenes.push_back({std::move(name), std::move(description), make});
    std::sort(scenes.begin(), scenes.end(), [](const SceneInfo &a, const SceneInfo &b) {
      return a.name < b.name;
    });
  }

  const std::vector<SceneInfo> &
  scene_registry()
  {
    return registrations();
  }
} // namespace cairn
