#pragma once

#include <memory>

#include "cases/driver/scene.h"

namespace cairn
{
  /// The elastic far field around a circular hole verified against Kirsch
  /// (issue 5): errors at the wall, L2 errors, convergence and box studies.
  std::unique_ptr<Scene> make_kirsch_scene();
} // namespace cairn
