#pragma once

#include <memory>

#include "cases/driver/scene.h"

namespace cairn
{
  std::unique_ptr<Scene> make_lattice_scene();
  std::unique_ptr<Scene> make_collision_scene();
  std::unique_ptr<Scene> make_incline_scene();
  std::unique_ptr<Scene> make_deposition_scene();
  std::unique_ptr<Scene> make_gas_scene();
  std::unique_ptr<Scene> make_kelvin_relaxation_scene();
  std::unique_ptr<Scene> make_lab_scene();
  std::unique_ptr<Scene> make_bonded_lattice_scene();
  std::unique_ptr<Scene> make_viscoelastic_sweep_scene();
  std::unique_ptr<Scene> make_kelvin_pile_scene();
  std::unique_ptr<Scene> make_hard_oscillator_scene();
  std::unique_ptr<Scene> make_hard_size_contrast_scene();
  std::unique_ptr<Scene> make_tunnel_scene();
  std::unique_ptr<Scene> make_coupling_rigid_scene();
  std::unique_ptr<Scene> make_hard_stiffness_contrast_scene();
  std::unique_ptr<Scene> make_hard_impact_scene();
  std::unique_ptr<Scene> make_hard_avalanche_scene();
  std::unique_ptr<Scene> make_creep_assembly_scene();
} // namespace cairn
