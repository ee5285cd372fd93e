#pragma once

#include <memory>

#include "cases/driver/scene.h"

namespace cairn
{
  /// The tunnel scene (tunnel.cc), registered by tunnel_registration.cc.
  std::unique_ptr<Scene> make_tunnel_scene();
} // namespace cairn
