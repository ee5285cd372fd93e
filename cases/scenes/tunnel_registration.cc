// The tunnel scene's registration, kept beside tunnel.cc until that file registers itself
// (then this file goes, with dem_scenes.h).
#include "dem_scenes.h"

namespace cairn
{
  namespace
  {
    const SceneRegistration registration(
      "tunnel", "coupled tunnel excavation: particle zone + far field", make_tunnel_scene);
  } // namespace
} // namespace cairn
