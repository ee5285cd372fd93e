// The scenes the driver knows: one line per scene.
#include "cases/driver/scene.h"
#include "dem_scenes.h"
#include "kirsch.h"

namespace cairn
{
  const std::vector<SceneInfo> &scene_registry()
  {
    static const std::vector<SceneInfo> scenes = {
      {"lattice", "periodic hexagonal lattice: throughput benchmark and energy conservation",
       &make_lattice_scene},
      {"collision", "two balls colliding head-on: contact duration and restitution",
       &make_collision_scene},
      {"incline", "a disc on an inclined wall: sticking, sliding, rolling", &make_incline_scene},
      {"deposition", "gravity deposition into a periodic box: floor reaction = weight",
       &make_deposition_scene},
      {"gas", "dense colliding assembly in a periodic box (rank-count independence)",
       &make_gas_scene},
      {"kelvin_relaxation", "two balls: Kelvin/Burgers relaxation and creep (seed Fig. 2)",
       &make_kelvin_relaxation_scene},
      {"lab", "bonded specimen: genesis and uniaxial, biaxial or Brazilian test",
       &make_lab_scene},
      {"bonded_lattice", "elastic bonded hexagonal lattice against its closed-form E and nu",
       &make_bonded_lattice_scene},
      {"viscoelastic_sweep", "Kelvin contact: error and ns/update against dt/tau", &make_viscoelastic_sweep_scene},
      {"kelvin_pile", "gravity pile with Kelvin contacts creeping to its relaxed state", &make_kelvin_pile_scene},
      {"hard_oscillator", "ball pressed on a fixed ball: 10^7-step undamped oscillation (issue 8)", &make_hard_oscillator_scene},
      {"hard_size_contrast", "radius ratio 10 packing: engine contacts = brute force (issue 8)", &make_hard_size_contrast_scene},
      {"tunnel", "coupled tunnel excavation: particle zone + far field (issue 6)", &make_tunnel_scene},
      {"coupling_rigid", "rigid translation and rotation through the overlap coupling: zero coupling force (issue 6)", &make_coupling_rigid_scene},
      {"hard_stiffness_contrast", "bonds 1e11 N/m beside contacts 1e8 N/m: the step adapts, dt/10 agrees (issue 8)", &make_hard_stiffness_contrast_scene},
      {"hard_impact", "a fast ball hits a wall or a bonded slab: refused or no tunnelling (issue 8)", &make_hard_impact_scene},
      {"hard_avalanche", "bonded block crushed past its peak: energy balance of the bond avalanche (issue 8)", &make_hard_avalanche_scene},
      {"creep_assembly", "hexagonal assembly under constant stress, creep steps in physical time against J(t)/J(0)", &make_creep_assembly_scene},
      {"kirsch", "elastic far field around a circular hole vs Kirsch (issue 5)", &make_kirsch_scene},
    };
    return scenes;
  }
} // namespace cairn
