# Creep time stepping (dem/creep.h, docs/creep.md): the hexagonal assembly of
# cases/verification/creep.prm, periodic in x on a floor, loaded by constant forces on its top
# balls; every chain (normal, shear, ball-ball, ball-floor) has K_k/K_m = 4, C_k/K_k = 1 day
# (Burgers: C_m/K_m = 100 days), so its strain is the instantaneous strain times
# J(t)/J(0) = 1 + (K_m/K_k)(1 - exp(-K_k t/C_k)) + K_m t/C_m for any creep step.
# Tolerance 1e-3 on the relative error of eps(t)/eps(0) at every creep step (and of a second
# displacement, the middle of the columns): the measured errors are ~1e-6, from the residual
# imbalance of each equilibrium (unbalanced ratio 1e-7) and the geometric nonlinearity of a
# strain of 1.2e-5 (times J/J(0) <= 2.25); the creep during the explicit steps' own time
# (~1e3 steps of 2.4e-5 s against one day) is ~1e-10. The bound leaves three orders of margin
# and fails for a wrong creep kernel (a first-order error of the exponential, or a missing
# K_m du_c, is of the order of the creep itself, 0.25). The other checks: the case is the
# exact one (homogeneous), no contact made or lost, the shear chains carry load (mean |f_s|
# over mean f_n), every equilibrium reached its ratio.
set(_creep_exact "homogeneous" "contacts_initial == contacts_final" "shear_over_normal_force > 0.1"
    "equilibria_converged" "max_relative_error < 1e-3")
# Creep steps of 10 retardation times (12.5 relaxation times C_k/(K_m+K_k)) over 100 days.
cairn_case(creep_kelvin_steps_10tr verification/creep.prm
  SET "Creep/initial step=864000" "Creep/minimum step=864000" "Creep/duration=8640000"
  CHECK ${_creep_exact} "min_creep_step_over_retardation > 10*(1 - 1e-9)"
        "abs(creep_ratio_closed_form_final - 1.25) < 1e-6")
# Adaptive steps from 0.01 day over 20 days (the transient); the step grows (fewer than 200
# creep steps for 20 days) as the force change stays at the equilibrium tolerance.
cairn_case(creep_kelvin_adaptive verification/creep.prm
  CHECK ${_creep_exact} "creep_steps < 200" "max_creep_step_over_retardation > 1")
# Burgers (secondary creep): steps of 10 days over 100 days, J(t)/J(0) = 1 + 0.25 + 1 = 2.25
# at the end (exp(-100) = 0).
cairn_case(creep_burgers_steps_10tr verification/creep.prm
  SET "Contact/model=burgers" "Creep/initial step=864000" "Creep/minimum step=864000"
      "Creep/duration=8640000"
  CHECK ${_creep_exact} "min_creep_step_over_retardation > 10*(1 - 1e-9)"
        "abs(creep_ratio_closed_form_final - 2.25) < 1e-5")
# Error table, same shapes: fixed steps from 0.1 to 10 retardation times, compared with the
# closed form at 10 and 20 days: 1e-3 (as above) on the sum of the errors of all steps (the errors are non-negative).
cairn_case(creep_error_table_same_shape verification/creep.prm
  SET "Creep/error table steps=0.1, 0.5, 1, 2, 5, 10" "Creep/samples=2"
      "Creep/error table reference step=0.05"
  CHECK "homogeneous" "math.fsum(table_error_closed_form) < 1e-3"
        "math.fsum(table_error_reference) < 1e-3")
# Error table, shapes not the same (the shear chains' retardation time 10 days, the normal
# ones' 1 day): the forces redistribute and the creep stepping is a splitting. Against a
# reference with steps of 0.05 day, the error shrinks with the step (first order: from 2 to 0.5
# days by more than 2x) and is below 1e-4 at 0.1 day (the reference's own splitting error,
# about half of that at 0.1 day, is ~5e-6).
cairn_case(creep_error_table_splitting verification/creep.prm
  SET "Creep/error table steps=0.1, 0.5, 1, 2, 5, 10" "Creep/samples=2"
      "Creep/error table reference step=0.05" "Contact/Viscoelastic/Shear/C_k=1.728e14"
      "Wall contact/Viscoelastic/Shear/C_k=1.728e14"
  CHECK "not homogeneous" "table_error_reference[0] < 1e-4"
        "table_error_reference[3] > 2*table_error_reference[1]"
        "table_error_reference[4] > table_error_reference[2]")

# The lab's creep test (cases/lab/creep.prm) on an 8 x 16 m specimen held at 20 MPa (half
# the UCS, no bond breaks) for 10 days, ten retardation times. The contacts' chains all have
# K_k = K_m: a contact alone ends exactly twice as compliant; the parallel bonds and their
# moments do not creep. For a linear network under a constant load, softening every element by
# at most a factor 2 makes it at most 2x as compliant and never stiffer (monotonicity of an
# elastic network in its stiffnesses, applied to the relaxed state): the specimen's strain ratio
# lies in (1, 2]. The lower side is checked at 1 + 1e-3, above the equilibrium noise (the linear
# run below moves by 2e-5); a friction slip could in principle exceed 2, hence no cracks and
# the upper side as measured on the relaxed network. The servo platens hold the stress within
# 1 % (measured 2e-5) at every record.
set(_lab_creep_small "Specimen/width=8" "Specimen/height=16" "Creep/duration=864000"
    "Test/creep stress=20e6")
# The Kelvin run makes and saves the specimen; the other two load it (the same packing).
set(_lab_creep_spec ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_creep_specimen.bin)
cairn_case(lab_creep_kelvin_bounds lab/creep.prm SET ${_lab_creep_small}
  "Specimen/save to=${_lab_creep_spec}"
  CHECK "creep_cracks == 0" "creep_equilibria_converged" "creep_stress_max_deviation < 1e-2"
        "1 + 1e-3 < creep_strain_ratio <= 2" "creep_rupture_time_s < 0")
# Burgers adds the Maxwell dashpot (C_m/K_m = 100 days): after 10 days a contact alone is
# 1 + 1 + 0.1 = 2.1 times as compliant, the bound here.
cairn_case(lab_creep_burgers_bounds lab/creep.prm SET ${_lab_creep_small} "Contact/model=burgers"
  "Specimen/load from=${_lab_creep_spec}"
  CHECK "creep_cracks == 0" "creep_equilibria_converged" "creep_stress_max_deviation < 1e-2"
        "1 + 1e-3 < creep_strain_ratio <= 2.1")
# Linear contacts do not creep: the held specimen keeps its strain over the 10 days to 1e-3
# (the residual of each equilibrium, unbalanced ratio 1e-5, moves it by ~1e-5).
cairn_case(lab_creep_linear_none lab/creep.prm SET ${_lab_creep_small} "Contact/model=linear"
  "Specimen/load from=${_lab_creep_spec}"
  CHECK "creep_equilibria_converged" "abs(creep_strain_ratio - 1) < 1e-3")
set_tests_properties(lab_creep_burgers_bounds.run lab_creep_linear_none.run PROPERTIES
  FIXTURES_REQUIRED lab_creep_kelvin_bounds)
