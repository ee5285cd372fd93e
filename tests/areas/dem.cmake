# The engine: contacts, walls, servos, deposition, MPI, and the viscoelastic contact laws,
# each against its analytic solution or a conservation law.
# Head-on collision, undamped. The contact is resolved with 2000 steps and the crossing times
# are interpolated linearly: the central-difference phase error (omega dt)^2/24 ~ 1e-7 bounds
# the duration error; 1e-5 leaves two orders of margin. Restitution 1: energy is conserved
# exactly by the undamped linear contact up to O((omega dt)^2) -> 1e-6.
cairn_case(collision_undamped verification/collision.prm
  CHECK "contact_duration_relative_error < 1e-5" "abs(restitution - 1) < 1e-6")
# Damped (beta = 0.3): the dashpot sees the velocity of the previous half step, a first-order
# error of about beta omega_0 dt = 0.3 pi / 2000 = 4.7e-4; tolerance 2e-3.
cairn_case(collision_damped verification/collision.prm
  SET "Damping/viscous normal ratio=0.3"
  CHECK "contact_duration_relative_error < 2e-3" "restitution_error < 2e-3"
        "abs(restitution_analytic - math.exp(-0.3*math.pi/math.sqrt(1-0.09))) < 1e-12")
# JSON input (the same scene from a .json case, approach speed 2 m/s: the duration of a linear
# contact does not depend on the speed).
cairn_case(collision_json verification/collision.json
  CHECK "contact_duration_relative_error < 1e-5" "parameters['Collision']['approach speed'] == '2'")
# The same collision on 2 ranks (the balls sit on different ranks): the same analytic checks.
cairn_case(collision_2ranks verification/collision.prm NP 2
  CHECK "contact_duration_relative_error < 1e-5" "abs(restitution - 1) < 1e-6")

# Disc on a 20 degree incline. Tolerance 1e-3 of g sin(theta): the elastic contact adds
# oscillations of the normal and shear springs (amplitude ~ m g / k ~ 1e-6 m) to the rigid-body
# motion s = a t^2/2 ~ 0.1 m; the fit of a over 0.5 s sees them at the 1e-5 level.
cairn_case(incline_roll verification/incline.prm
  CHECK "regime == 'roll'" "acceleration_error_over_g_sin_theta < 1e-3"
        "abs(acceleration_analytic_m_s2 - 2/3*9.81*math.sin(math.radians(20))) < 1e-12")
cairn_case(incline_stick verification/incline.prm SET "Incline/fix rotation=true"
  CHECK "regime == 'stick'" "acceleration_error_over_g_sin_theta < 1e-3")
cairn_case(incline_slide verification/incline.prm
  SET "Incline/fix rotation=true" "Wall contact/friction=0.2"
  CHECK "regime == 'slide'" "acceleration_error_over_g_sin_theta < 1e-3"
        "abs(acceleration_analytic_m_s2 - 9.81*(math.sin(math.radians(20)) - 0.2*math.cos(math.radians(20)))) < 1e-12")

# Energy of the undamped lattice over 10^5 steps at the automatic step: leapfrog is
# symplectic, so the energy oscillates by O((omega dt)^2) without a trend; the bound is a drift
# below 1e-4.
cairn_case(energy_conservation verification/energy.prm
  CHECK "energy_drift_relative is not None and abs(energy_drift_relative) < 1e-4")

# Gravity deposition of 10^4 balls to an unbalanced-force ratio of 1e-5: the floor carries the
# whole weight (the x axis is periodic, there are no side walls). At ratio 1e-5 the mean
# unbalanced force is 1e-5 of the mean contact force, so the floor reaction differs from the
# weight by far less than the 1e-3 bound.
cairn_case(deposition verification/deposition.prm NP 2
  CHECK "converged" "floor_reaction_relative_error < 1e-3" "balls == 10000")

# The same with a servo wall pressing on top with 2 kPa (REFERENCE.md 3.2): the servo holds its
# target, and the floor carries weight + top force; a smaller deposit (5000 balls) to save time.
cairn_case(deposition_servo verification/deposition.prm NP 2
  SET "Deposition/rows=25" "Deposition/top stress=2000"
  CHECK "converged" "floor_reaction_relative_error < 1e-3"
        "abs(top_wall_force_N/top_wall_target_N - 1) < 1e-3")

# 1 rank against 2 ranks: a dense, colliding, frictional assembly, 10^4 steps. The bound is
# 1e-12 relative; the engine is built to be bitwise identical (dem/forces.h).
cairn_case(mpi_gas_1rank verification/mpi_gas.prm)
cairn_case(mpi_gas_2ranks verification/mpi_gas.prm NP 2)
add_test(NAME mpi_gas.compare
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/compare_balls.py
          ${CMAKE_CURRENT_BINARY_DIR}/runs/mpi_gas_1rank/balls.csv
          ${CMAKE_CURRENT_BINARY_DIR}/runs/mpi_gas_2ranks/balls.csv 1e-12)
set_tests_properties(mpi_gas.compare PROPERTIES FIXTURES_REQUIRED "mpi_gas_1rank;mpi_gas_2ranks")

# The lattice benchmark scene at a small size runs and reports its figures (speed itself is
# measured by the benchmark, never by a test).
cairn_case(lattice_smoke bench/lattice.prm SET "Lattice/balls=2000" "Lattice/steps=200"
  CHECK "balls > 1900" "contacts == 3*balls" "particle_steps_per_s > 0")
# Bonded: every touching pair of the lattice (3 per disc) gets one unbreakable bond, none breaks.
cairn_case(lattice_bonded_smoke bench/lattice.prm
  SET "Lattice/balls=2000" "Lattice/steps=200" "Lattice/bonded=true"
  CHECK "bonds == 3*balls" "bonds_intact == bonds" "bond_updates_per_s > 0")

# The seed paper's relaxation test (Kelvin contacts). Exponential update: exact for a held
# overlap at any step, so round-off (1e-12). Trapezoidal at dt/tau = 2e-3: the Crank-Nicolson
# error of exp(-t/tau) is at most (dt/tau)^2/12 = 3.3e-7 of the transient; tolerance 1e-6.
cairn_case(kelvin_relaxation_exponential verification/kelvin_relaxation.prm
  CHECK "max_relative_error < 1e-12" "max_relative_error_shear < 1e-12"
        "abs(relaxed_force_analytic_N - 0.05*1e7*1e7/2e7) < 1e-6"
        "abs(final_normal_force_N/(2.5e5*(1 + math.exp(-2*5))) - 1) < 1e-12")
cairn_case(kelvin_relaxation_trapezoidal verification/kelvin_relaxation.prm
  SET "Contact/Viscoelastic/integrator=trapezoidal"
  CHECK "max_relative_error < 1e-6" "max_relative_error_shear < 1e-6")
# K_k != K_m (the case where the paper's Eq. 21 is 20 % off), other overlap and step: the
# matching analytic curve. Trapezoidal at dt/tau = 0.1: error <= (0.1)^2/12 of the transient,
# which is K_m/(K_m+K_k) = 1 % of the force: < 1e-4.
cairn_case(kelvin_relaxation_stiff_kelvin_unit verification/kelvin_relaxation.prm
  SET "Contact/Viscoelastic/Normal/K_k=1e9" "Contact/Viscoelastic/Shear/K_k=1e9"
      "Relaxation/overlap=0.02" "Time stepping/time step=1e-3"
      "Contact/Viscoelastic/integrator=trapezoidal"
  CHECK "max_relative_error < 1e-4" "max_relative_error_shear < 1e-4")
# Creep under a constant force. The ball has mass: the dynamic force m u'' is 1e-7 of F0.
cairn_case(kelvin_creep verification/kelvin_relaxation.prm SET "Relaxation/mode=creep"
  CHECK "max_relative_error < 1e-6")
cairn_case(burgers_creep verification/kelvin_relaxation.prm
  SET "Relaxation/mode=creep" "Contact/model=burgers"
      "Contact/Viscoelastic/Normal/C_m=1e8" "Contact/Viscoelastic/Shear/C_m=1e8"
  CHECK "max_relative_error < 1e-6")
# Error against dt/tau, timings off (a test never checks speed). Trapezoidal: Crank-Nicolson is
# second order; over dt/tau <= 0.1 the leading error term (dt/tau)^2/12 dominates the next one
# by 1/(dt/tau)^2 >= 100, so the fitted slope is 2 within ~1e-2: [1.9, 2.1]. Exponential: exact
# for a held overlap at any step, only round-off accumulates, ~n eps with n <= 5000 steps: 1e-12.
cairn_case(viscoelastic_sweep bench/viscoelastic_sweep.prm SET "Sweep/timing seconds=0"
  CHECK "trapezoidal_order > 1.9" "trapezoidal_order < 2.1" "trapezoidal_order_points >= 2"
        "exponential_max_error < 1e-12")
# Gravity pile with Kelvin contacts. Critical step: the scene rebuilds PFC's estimate with K_m
# from a brute-force contact count, the same arithmetic: round-off (1e-12); with the relaxed
# stiffness (half of K_m here, normal and shear) it would be sqrt(2) larger (1e-9, round-off).
# Energy (kinetic + springs + gravity) between records: dashpots and slip only dissipate; the
# central-difference energy error of the contact vibrations is far smaller than what the
# viscous dashpots (ratio 0.2) remove over a record (100 steps, several periods of the fastest
# mode), and in the settled pile the energy still falls by ~1e-4 J per record (4e-7 of the
# 240 J scale) through the Kelvin dashpots: 1e-9 of the scale is round-off margin only.
# Creep: at rest (unbalanced ratio < 1e-6) the floor carries the weight W, so K_m sum(floor
# overlaps)/W = 1 + (K_m/K_k)(1 - exp(-K_k (T - s)/C_k)) for a load applied at s in
# [0, t_settled]: between the two bounds the scene reports; 2e-3 covers floor contacts that
# open or close during the creep (they restart from the instantaneous state). All contacts:
# the mean overlap against the settled record is diluted by contacts that form while the pile
# compacts, so only "at least half way to the relaxed ratio 2" is checked.
cairn_case(kelvin_pile verification/kelvin_pile.prm
  CHECK "critical_time_step_relative_error < 1e-12"
        "abs(critical_time_step_from_relaxed_s/critical_time_step_s - math.sqrt(2)) < 1e-9"
        "energy_max_increase_relative < 1e-9" "unbalanced_ratio_final < 1e-6"
        "mean_overlap_ratio_final > mean_overlap_ratio_creep_low_floor*(1 - 2e-3)"
        "mean_overlap_ratio_final < mean_overlap_ratio_creep_high_floor*(1 + 2e-3)"
        "mean_overlap_ratio_final < mean_overlap_ratio_relaxed*(1 + 2e-3)"
        "mean_overlap_ratio_all_contacts_final > 1 + 0.5*(mean_overlap_ratio_relaxed - 1)")
# The same with flat joints (Lattice/bond model = flat joint): one interface per touching pair,
# none breaks or opens.
cairn_case(lattice_flat_joint_smoke bench/lattice.prm
  SET "Lattice/balls=2000" "Lattice/steps=200" "Lattice/bonded=true" "Lattice/bond model=flat joint"
  CHECK "bonds == 3*balls" "bonds_intact == bonds" "bond_model == 'flat joint'"
        "bond_updates_per_s > 0")
