# The overlap coupling between the far field and the particles: patch test, rigid motion,
# the elastic tunnel against Kirsch.
# Patch test (REFERENCE.md 6 test 2): a linear elastic bonded lattice tied to the far field at
# the uniform in-situ stress, no hole. References: the applied stress. Tolerance 2 % (the bound asked of the coupling);
# measured 0.6 % (zone), 0.7 % (band), 1.4 % (rings: Love-Weber sampling of a ring of a lattice).
cairn_case(coupling_patch verification/coupling_patch.prm
  CHECK "in_situ_zone_stress_error < 0.02" "in_situ_band_stress_error < 0.02"
        "in_situ_ring_stress_error < 0.02")
cairn_case(coupling_patch_2ranks verification/coupling_patch.prm NP 2
  CHECK "in_situ_zone_stress_error < 0.02" "in_situ_band_stress_error < 0.02"
        "in_situ_ring_stress_error < 0.02")
# Rigid motion (REFERENCE.md 6 test 3): an unstressed bonded lattice tied to the far field
# (not pinned: the ties hold it, as in the tunnel), translated by 1 mm and then rotated by 1e-6
# rad about the centre, every ball's velocity and spin prescribed, one exchange. Reference:
# zero coupling force and zero contact/bond force. Tolerances: the tie forces' magnitudes
# summed over the band balls below 1e-4 of k sum |u| (what the ties would pull if the far field
# did not follow): the far field's displacements are rounded to 1e-10 m (1e-7 of the 1 mm
# translation, 1e-5 of the 1e-5 m rotation at r = 10 m) and a ball's straight path differs
# from the arc by theta^2 r / 2 = 5e-12 m; measured 4e-11 and 3e-6. Contact + bond forces
# below 1e-6 of k |u|_max (second order in theta; measured 4e-11, 3e-9). With the far field
# pinned at two corners instead, the same motions give 5e-4 and 6e-2 (the pins hold it).
cairn_case(coupling_rigid verification/coupling_rigid.prm
  CHECK "translation_tie_force_ratio < 1e-4" "rotation_tie_force_ratio < 1e-4"
        "translation_pair_force_ratio < 1e-6" "rotation_pair_force_ratio < 1e-6")
cairn_case(coupling_rigid_2ranks verification/coupling_rigid.prm NP 2
  CHECK "translation_tie_force_ratio < 1e-4" "rotation_tie_force_ratio < 1e-4"
        "translation_pair_force_ratio < 1e-6" "rotation_pair_force_ratio < 1e-6")
# Elastic tunnel through the coupling against Kirsch (far field 20 a, REFERENCE.md 4.1) with the
# far field's measured G and nu: side-wall convergence within 5 %; the crown's convergence is
# small for sigma1 = 2 sigma3 (P - Q (3 - 4 nu) nearly cancels: a 0.03 error in nu moves it by
# 20 %), so it is checked to 5 % of the side-wall value; sigma_theta next to the wall (the
# balls of the sector ring a + 2 R_max < r < a + 2 R_max + 4 R_mean, +-10 degrees, PFC's
# measurement region, against Kirsch at their centres) within 10 % at both: the bound asked of the coupling.
# Measured +1.3 % at the crown, -7.3 % at the side wall (where sigma_theta = 3 p_y - p_x is
# the small difference of two terms); the rings further out scatter by 2-5 % (ball scale,
# sigma_theta_profile.csv). The contact-point average over the same ring gave -12 % at the
# crown (a ring edge between rows of the lattice, tunnel.cc).
cairn_case(coupling_kirsch verification/coupling_kirsch.prm
  CHECK "abs(wall_convergence_sidewall_m / kirsch_convergence_sidewall_m - 1) < 0.05"
        "abs(wall_convergence_crown_m - kirsch_convergence_crown_m) < 0.05 * kirsch_convergence_sidewall_m"
        "abs(sigma_theta_sidewall_MPa / kirsch_sigma_theta_sidewall_MPa - 1) < 0.10"
        "abs(sigma_theta_crown_MPa / kirsch_sigma_theta_crown_MPa - 1) < 0.10"
        "cracks_tension + cracks_shear == 0")
# The same elastic tunnel excavated all at once (Tunnel/release = at once: the supports dropped
# with no predictor, 2000 dynamic steps, then the relaxation with a coarse correction at every
# exchange; the stage limit raised to 60 000 steps, it settles in about 31 500). A linear
# elastic network without breakage or slip (unbreakable bonds, friction 100) has one
# equilibrium whatever the path: the at-once run must end where the staged run coupling_kirsch
# ends. Tolerance 1 % of the staged side-wall convergence on both the side wall and the crown
# (whose convergence is a tenth of the side wall's): the size of the staged run's own distance
# from the elastic solution of the same box (elastic_box_convergence_*: 0.6 % at the side wall,
# 0.8 % of the side-wall value at the crown), which is what the relaxation tolerances (ratio
# 1e-4, anchors 1e-6 R) leave; measured 0.2 % and 0.4 %. Against the elastic solution of the
# same box directly: within 2 % of its side-wall convergence at both (the coupling's bound of
# coupling_patch; measured 0.5 % and 1.3 %). The Kirsch checks of coupling_kirsch hold as well. Cost: 125 s on 1 rank at load 7 on 2 cores, about 40 s of CPU.
cairn_case(coupling_kirsch_at_once verification/coupling_kirsch.prm
  SET "Tunnel/release=at once" "Tunnel/maximum stage steps=60000"
  CHECK "release == 'at once'" "excavation_converged == True"
        "abs(wall_convergence_sidewall_m / elastic_box_convergence_sidewall_m - 1) < 0.02"
        "abs(wall_convergence_crown_m - elastic_box_convergence_crown_m) < 0.02 * elastic_box_convergence_sidewall_m"
        "abs(wall_convergence_sidewall_m / kirsch_convergence_sidewall_m - 1) < 0.05"
        "abs(wall_convergence_crown_m - kirsch_convergence_crown_m) < 0.05 * kirsch_convergence_sidewall_m"
        "abs(sigma_theta_sidewall_MPa / kirsch_sigma_theta_sidewall_MPa - 1) < 0.10"
        "abs(sigma_theta_crown_MPa / kirsch_sigma_theta_crown_MPa - 1) < 0.10"
        "cracks_tension + cracks_shear == 0")
add_test(NAME coupling.kirsch_at_once_as_staged
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/same_equilibrium.py
          ${CMAKE_CURRENT_BINARY_DIR}/runs/coupling_kirsch/summary.json
          ${CMAKE_CURRENT_BINARY_DIR}/runs/coupling_kirsch_at_once/summary.json 0.01)
set_tests_properties(coupling.kirsch_at_once_as_staged PROPERTIES
  FIXTURES_REQUIRED "coupling_kirsch;coupling_kirsch_at_once" PASS_REGULAR_EXPRESSION "all checks passed")
