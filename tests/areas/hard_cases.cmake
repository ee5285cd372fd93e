# Hard cases (cases/hard/README.md): the time step at its edge, long runs, size and stiffness
# contrast, fast impacts, bond avalanches, stiff viscoelastic limits.
# 1. Time step at the edge: the undamped lattice, no slip (mu 1000), random velocities, 2x10^4
# steps at 0.5, 0.9, 1.0 of the PFC estimate dt_est = 3.07e-5 s. Bounded: an unstable mode
# multiplies the energy by orders of magnitude within 10^2-10^3 steps (5.34e-5 s blows up at
# step 135), so a drift below 1e-3 means no growth; the fluctuation of the mid-step energy of
# leapfrog is (omega dt)^2/4 of a mode's energy (derived in hard_oscillator.cc), at most
# (omega_max dt)^2/4 = (2 f dt_est/dt_lim)^2/4 with dt_lim = 5.3307e-5 s: 0.083, 0.27, 0.33.
foreach(_f 0.5 0.9 1.0)
  if(_f STREQUAL "0.5")
    set(_b 0.083)
  elseif(_f STREQUAL "0.9")
    set(_b 0.27)
  else()
    set(_b 0.33)
  endif()
  cairn_case(hard_timestep_${_f} hard/timestep_edge.prm SET "Time stepping/safety factor=${_f}"
    CHECK "abs(time_step_s/critical_time_step_s - ${_f}) < 1e-12"
          "abs(critical_time_step_s - math.sqrt(2700*math.pi*0.04/(6*6e10))) < 1e-6*critical_time_step_s"
          "abs(energy_drift_relative) < 1e-3" "energy_fluctuation_relative < ${_b}")
endforeach()
# The true limit: dt_lim = 2/omega_max of the lattice's dynamical matrix (translation and
# rotation, the engine's contact kinematics), computed by cases/hard/lattice_modes.py; it must
# lie in the interval bisected by hand with the engine: stable 2x10^4 steps at 5.330e-5 s,
# guard at step 315 at 5.332e-5 s.
add_test(NAME hard_lattice_modes
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/cases/hard/lattice_modes.py --check 5.330e-5 5.332e-5)
# Just below the true limit (0.994 dt_lim, 1.73 x the estimate, allowed explicitly): linear
# stability holds, so the energy stays bounded (same bound on the drift as above).
cairn_case(hard_timestep_below_limit hard/timestep_edge.prm
  SET "Time stepping/time step=5.30e-5" "Time stepping/allow above critical=true"
  CHECK "abs(energy_drift_relative) < 1e-3")
# Just above it (1.013 dt_lim): the q = 0 rotation mode grows by ~1.3x per step; the guard must
# stop the run with one line naming the ball and the step, exit code 1, never a silent NaN.
add_test(NAME hard_timestep_above_limit
  COMMAND ${CAIRN_EXPECT_ERROR} 1 "moved" -- $<TARGET_FILE:cairn>
          ${CMAKE_SOURCE_DIR}/cases/hard/timestep_edge.prm --set "Time stepping/time step=5.40e-5"
          --set "Time stepping/allow above critical=true"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/hard_timestep_above_limit)
# Item 1 on a bonded UCS specimen: the avalanche block's UCS form (1840 balls, 5440 bonds,
# free sides), undamped (local damping 0), at 0.5, 0.9 and 1.0 of the estimate: the energy
# stays bounded, i.e. the platens' work = strain + kinetic + slip + dashpots + broken bonds
# within 2 % (the avalanche's bound) at every record (measured 0.05 %, 0.37 %, 0.42 %; with
# bonds breaking the energy is not a constant, the balance is the bound).
set(_ucs "Loading/periodic sides=false" "Wall contact/friction=0.5" "Bonds/strength std=10e6"
         "Loading/platen speed=0.2" "Loading/post-peak fraction=0.2" "Damping/local damping=0")
foreach(_f 0.5 0.9 1.0)
  cairn_case(hard_timestep_ucs_${_f} hard/avalanche.prm
    SET ${_ucs} "Time stepping/safety factor=${_f}"
    CHECK "energy_residual_relative_max < 0.02" "bonds_broken > 1000")
endforeach()
# Above the true limit: measured stable (residual 1.35 %) at 1.5 x the estimate, energy created
# at 1.75 x (93 % off) and 2 x (7e4 %): the margin is between 1.5 and 1.75 (the lattice's 1.74).
# At 2 x the estimate (8.906e-8 s) the spin mode grows while the bonds it breaks keep every
# move below the move guards: the energy guard (10 % of the work) stops the run with one line.
add_test(NAME hard_timestep_ucs_above_limit
  COMMAND ${CAIRN_EXPECT_ERROR} 1 "the energy balance is off by" -- $<TARGET_FILE:cairn>
          ${CMAKE_SOURCE_DIR}/cases/hard/avalanche.prm --set "Loading/periodic sides=false"
          --set "Wall contact/friction=0.5" --set "Bonds/strength std=10e6"
          --set "Loading/platen speed=0.2" --set "Loading/post-peak fraction=0.2"
          --set "Damping/local damping=0" --set "Time stepping/time step=8.906e-8"
          --set "Time stepping/allow above critical=true"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/hard_timestep_ucs_above_limit)
# 7. Long run (short form, 10^5 steps, omega dt = 0.65). Against the exact discrete solution
# A cos(theta n): positions ~0.2 m carry ~4e-17 m of rounding per step against A = 5e-5 m, a
# random walk of ~3e-10 A over 10^5 steps: 1e-8. Frequency from upward zero crossings (linear
# interpolation, error bounded per crossing, not accumulating) over 10^4 periods: 1e-6 of
# omega_num, and the measured shift against the continuous omega equals the predicted
# (2/dt) asin(omega dt/2)/omega - 1 = 1.87e-2 to the same 1e-6. The mid-step energy fluctuates
# by exactly (omega dt)^2/4 (algebra); its drift, as means over the first and last tenth (1059
# periods, a non-integer number), is bounded by the fluctuation / periods ~ 1e-4. The leapfrog
# invariant H is conserved up to round-off (1e-9). The contact never opens (min overlap
# delta0 - A = 0.5 delta0) and is the one contact at every step.
cairn_case(hard_oscillator hard/oscillator.prm
  CHECK "abs(phase_error_vs_discrete_max_rad) < 1e-8"
        "abs(frequency_error_vs_central_difference) < 1e-6"
        "abs(frequency_error_vs_analytic - frequency_shift_predicted) < 1e-6"
        "abs(frequency_shift_predicted - 2/omega_dt*math.asin(omega_dt/2) + 1) < 1e-12"
        "abs(energy_fluctuation_relative - omega_dt**2/4) < 1e-6"
        "abs(energy_drift_relative) < 1e-4" "abs(shadow_energy_drift_relative) < 1e-9"
        "min_overlap_over_static > 0.5 - 1e-6" "contacts_min == 1" "contacts_max == 1")
# Shear history: a tangential load F_t = 0.2 mu F0 stretches the shear spring to F_t/k_s on
# average; the ball on a ball is an inverted pendulum, softer sideways by F0/(2R) = 5e-4 k_s,
# so 2e-3. A reset of the shear state would shift the mean by up to 2 F_t/k_s (order 1). It
# never slips (|F_s| <= 2 F_t < mu (F0 - k_n A)) and the contact never opens.
cairn_case(hard_oscillator_shear hard/oscillator.prm SET "Oscillator/tangential load=0.2"
  CHECK "tangential_mean_relative_error < 2e-3" "max_shear_over_friction_limit < 1"
        "contacts_min == 1" "min_overlap_m > 0")
# 3. Size contrast, radius ratio 10: the engine's touching contacts equal a brute-force count
# over all pairs at every one of the 30 records (exact integers), on 1 and 2 ranks; the fines do
# touch (2508 fine-large contacts when all are closed; rattling opens a few). Loose cages: the
# fines bounce across their cages, the Verlet list is rebuilt many times, still exact.
cairn_case(hard_size_contrast hard/size_contrast.prm
  CHECK "records_checked == 30" "records_mismatched == 0" "mean_fine_large_contacts > 2400")
cairn_case(hard_size_contrast_2ranks hard/size_contrast.prm NP 2
  CHECK "records_checked == 30" "records_mismatched == 0" "mean_fine_large_contacts > 2400")
cairn_case(hard_size_contrast_loose hard/size_contrast.prm
  SET "Size contrast/fine overlap=-8e-3" "Size contrast/fine speed=10"
  CHECK "records_checked == 30" "records_mismatched == 0" "list_builds > 5")
# 2. Stiffness contrast: bonds of 1e11 / 1e10 N/m (normal / shear) under unbonded rows with
# contacts of 1e8 N/m, walls of 1e10 N/m. The critical step must be PFC's estimate, rebuilt by
# brute force over all pairs, bonds and walls in the scene (same formula, independent
# counting: round-off only, 1e-12). Before the bonds the stiff floor sets it (a bottom ball:
# wall 2e10 + contacts 4 x 2e8 N/m); the bonds lower it by sqrt(6 x 1.1e11 / 2.08e10) = 5.6
# (5.5 checked; contacts alone would allow sqrt(6.6e11 / 1.2e9) = 23 times the bonded step).
# The same scene at a 10 times smaller step: the central-difference error is
# O((omega dt)^2) per unit time; at omega dt ~ 0.8 for the fastest (bond) modes, but the
# platen forces are carried by the slow, quasi-static contact modes: the bound is 1 %.
cairn_case(hard_stiffness_contrast hard/stiffness_contrast.prm
  CHECK "critical_time_step_relative_error < 1e-12"
        "critical_time_step_before_bonds_s / critical_time_step_s > 5.5"
        "bonds == 160" "steps_reference >= 10 * steps - 10"
        "force_max_relative_difference < 0.01"
        "position_max_difference_over_displacement < 0.01")
# 4. Fast impact at 0.2 R per step at the automatic step, on a wall and on a bonded slab: the
# impact guard refuses it with one line naming the ball, the step and the cause (exit 1).
add_test(NAME hard_impact_wall_refused
  COMMAND ${CAIRN_EXPECT_ERROR} 1 "ball 0 moved" -- $<TARGET_FILE:cairn>
          ${CMAKE_SOURCE_DIR}/cases/hard/impact.prm
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/hard_impact_wall_refused)
add_test(NAME hard_impact_slab_refused
  COMMAND ${CAIRN_EXPECT_ERROR} 1 "ball 33 moved" -- $<TARGET_FILE:cairn>
          ${CMAKE_SOURCE_DIR}/cases/hard/impact.prm --set "Impact/target=slab"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/hard_impact_slab_refused)
# With the impact guard off, the same 0.2 R per step: nothing tunnels (the centre never
# passes the wall line or the slab's top row) and the ball rebounds. Wall: the largest
# overlap of the continuous impact is v sqrt(m/k_n); the contact lasts pi/omega = 4.8 steps
# (omega dt = 0.65, whatever the speed), so the sampled maximum lies within
# 1 - cos(omega dt/2) = 5.3 % below it: 6 %. Restitution 1 up to the O(omega dt) error of a
# contact that starts and ends between steps: 5 % (measured 1.7 %).
# "Unguarded": both the impact guard and the overlap guard off.
cairn_case(hard_impact_wall_unguarded hard/impact.prm
  SET "Time stepping/impact fraction=0" "Time stepping/overlap guard=1e9"
  CHECK "tunneled == False" "rebound_speed_m_s > 0" "final_centre_height_over_radius > 1"
        "max_overlap_relative_error_wall < 0.06" "abs(restitution - 1) < 0.05")
cairn_case(hard_impact_slab_unguarded hard/impact.prm
  SET "Time stepping/impact fraction=0" "Time stepping/overlap guard=1e9" "Impact/target=slab"
  CHECK "tunneled == False" "rebound_speed_m_s > 0" "bonds == 72" "bonds_broken == 0")
# Just below the blow-up guard (0.45 R per step, 1.3 R of overlap with the slab's top ball):
# still no tunnelling through the bonded layer.
cairn_case(hard_impact_slab_045 hard/impact.prm
  SET "Time stepping/impact fraction=0" "Time stepping/overlap guard=1e9" "Impact/target=slab"
      "Impact/overlap per step=0.45"
  CHECK "tunneled == False" "rebound_speed_m_s > 0" "min_centre_height_over_radius > 0")
# Below the impact guard (0.05 R per step) the impact runs: same contact resolution as above,
# same tolerances; at a 10 times smaller step (same speed, omega dt = 0.065) the sampling error
# is 1 - cos(omega dt/2) = 5e-4 (2e-3 checked) and the restitution error O(omega dt) at most
# (5e-3 checked, measured 1.7e-4): the discrete reference converges to the analytic impact.
cairn_case(hard_impact_wall_slow hard/impact.prm SET "Impact/overlap per step=0.05"
  CHECK "tunneled == False" "max_overlap_relative_error_wall < 0.06" "abs(restitution - 1) < 0.05")
cairn_case(hard_impact_wall_slow_small_step hard/impact.prm
  SET "Impact/overlap per step=0.05" "Impact/step divisor=10"
  CHECK "tunneled == False" "max_overlap_relative_error_wall < 2e-3" "abs(restitution - 1) < 5e-3")
cairn_case(hard_impact_slab_slow hard/impact.prm
  SET "Impact/overlap per step=0.05" "Impact/target=slab"
  CHECK "tunneled == False" "rebound_speed_m_s > 0" "bonds_broken == 0")
# 5. Bond avalanche: platen work = strain + kinetic + local damping + slip + dashpots + broken
# bonds' strain energy, within 2 % (the bound) at every record once the platens have done 1 %
# of the work at the peak; thousands of bonds break, most of them within a few steps.
cairn_case(hard_avalanche hard/avalanche.prm
  CHECK "energy_residual_relative_max < 0.02" "bonds_broken > 2000"
        "bonds_broken_max_in_10_steps > 1000" "broken_bonds_J > 0.1 * boundary_work_J")
# The same on 2 ranks (the block is cut across its bonds; shared contacts and bonds are
# counted once, the wall work comes from the exact fixed-point wall sums).
cairn_case(hard_avalanche_2ranks hard/avalanche.prm NP 2
  CHECK "energy_residual_relative_max < 0.02" "bonds_broken > 2000"
        "bonds_broken_max_in_10_steps > 1000")
# With contact bonds (the contact springs held in tension, no slip while bonded): the same 2 %
# balance, with the contact springs' energy handed from the bond to the contact at each break
# (measured 0.26 %; a broken pair that got its contact force only a step after the break gives
# 6.9 %).
cairn_case(hard_avalanche_contact_bonds hard/avalanche.prm SET "Bonds/type=contact"
  CHECK "energy_residual_relative_max < 0.02" "bonds_broken > 2000"
        "bonds_broken_max_in_10_steps > 1000" "broken_bonds_J > 0.01 * boundary_work_J")
# The UCS form: free sides, platen friction 0.5 (slip at the platens), strengths 100 +- 10 MPa:
# failure spreads from the edges over hundreds of steps; the same 2 % balance.
cairn_case(hard_avalanche_ucs hard/avalanche.prm
  SET "Loading/periodic sides=false" "Wall contact/friction=0.5" "Bonds/strength std=10e6"
      "Loading/platen speed=0.2" "Loading/post-peak fraction=0.2"
  CHECK "energy_residual_relative_max < 0.02" "bonds_broken > 1000" "slip_J > 0.1 * boundary_work_J")
# 6. Viscoelastic stiff limits in the Kelvin pile: dt/tau = 100 and C_k -> 0 (dt/tau ~ 2e8).
# Exponential update: the total energy never rises between records (the contacts only
# dissipate; 1e-9 of the kinetic + strain scale is round-off margin) and no warning; the
# trapezoidal update is flagged with one warning line carrying the number.
cairn_case(hard_kelvin_dt_tau_100 hard/kelvin_stiff.prm
  CHECK "abs(dt_over_tau_normal - 100) < 1e-9" "energy_max_increase_relative < 1e-9")
cairn_case(hard_kelvin_ck_to_zero hard/kelvin_stiff.prm
  SET "Contact/Viscoelastic/Normal/C_k=1e-6" "Contact/Viscoelastic/Shear/C_k=5e-7"
      "Wall contact/Viscoelastic/Normal/C_k=1e-6" "Wall contact/Viscoelastic/Shear/C_k=5e-7"
  CHECK "dt_over_tau_normal > 1e8" "energy_max_increase_relative < 1e-9")
add_test(NAME hard_kelvin_trapezoidal_warned
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/expect_warning.py
          "Contact/Viscoelastic: dt/tau = 100 > 1 with the trapezoidal integrator" --
          $<TARGET_FILE:cairn> ${CMAKE_SOURCE_DIR}/cases/hard/kelvin_stiff.prm
          --set "Contact/Viscoelastic/integrator=trapezoidal" --set "Pile/duration=0.05"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/hard_kelvin_trapezoidal_warned)
add_test(NAME hard_kelvin_exponential_not_warned
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/expect_warning.py
          --none -- $<TARGET_FILE:cairn> ${CMAKE_SOURCE_DIR}/cases/hard/kelvin_stiff.prm
          --set "Pile/duration=0.05"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/hard_kelvin_exponential_not_warned)
