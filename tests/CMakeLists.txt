# Unit tests (GoogleTest) and regression cases (the real executable on a .prm, its summary.json
# checked against analytic references by check_summary.py).
# The environment of every MPI test (here and in fem/): mpirun as root, more ranks than cores
# allowed, and no binding (Open MPI binds a 1- or 2-rank job to the first cores, so two tests
# side by side under ctest -j 2 would share one).
set(CAIRN_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_hwloc_base_binding_policy=none")
file(GLOB CAIRN_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cc)
add_executable(cairn_unit_tests ${CAIRN_UNIT_TESTS})
target_link_libraries(cairn_unit_tests PRIVATE cairn_dem GTest::gtest cairn_warnings)
target_include_directories(cairn_unit_tests PRIVATE ${CMAKE_SOURCE_DIR})
add_test(NAME unit_tests COMMAND cairn_unit_tests)
# The same tests on 2 ranks (the engine tests run on MPI_COMM_WORLD).
add_test(NAME unit_tests_2ranks
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
          $<TARGET_FILE:cairn_unit_tests> ${MPIEXEC_POSTFLAGS})
set_tests_properties(unit_tests_2ranks PROPERTIES PROCESSORS 2
  ENVIRONMENT "${CAIRN_MPI_ENV}")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fem/CMakeLists.txt)
  add_subdirectory(fem)
endif()

# ------------------------------------------------------------------ regression cases
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(CAIRN_CHECK ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_summary.py)
set(CAIRN_EXPECT_ERROR ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/expect_error.py)

# The "--set" options of a list of "a/b=value" entries (a leading SET keyword is skipped).
function(cairn_set_options out_var)
  set(sets)
  foreach(s IN LISTS ARGN)
    if(NOT s STREQUAL "SET")
      list(APPEND sets --set "${s}")
    endif()
  endforeach()
  set(${out_var} ${sets} PARENT_SCOPE)
endfunction()

# cairn_case(NAME PRM NP <n> [SET a=b ...] CHECK "cond" ...): runs build/cairn on
# cases/PRM with n ranks, then checks its summary.json.
function(cairn_case name prm)
  cmake_parse_arguments(C "" "NP" "SET;CHECK" ${ARGN})
  if(NOT C_NP)
    set(C_NP 1)
  endif()
  set(out ${CMAKE_CURRENT_BINARY_DIR}/runs/${name})
  cairn_set_options(sets ${C_SET})
  if(C_NP GREATER 1)
    set(launcher ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${C_NP} ${MPIEXEC_PREFLAGS})
  else()
    set(launcher)
  endif()
  add_test(NAME ${name}.run
    COMMAND ${launcher} $<TARGET_FILE:cairn> ${CMAKE_SOURCE_DIR}/cases/${prm} ${sets}
            --output ${out})
  set_tests_properties(${name}.run PROPERTIES ENVIRONMENT "${CAIRN_MPI_ENV}"
    FIXTURES_SETUP ${name} PROCESSORS ${C_NP})
  if(C_CHECK)
    add_test(NAME ${name}.check COMMAND ${CAIRN_CHECK} ${out}/summary.json ${C_CHECK})
    set_tests_properties(${name}.check PROPERTIES FIXTURES_REQUIRED ${name})
  endif()
endfunction()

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
# symplectic, so the energy oscillates by O((omega dt)^2) without a trend; the issue asks for
# a drift below 1e-4.
cairn_case(energy_conservation verification/energy.prm
  CHECK "energy_drift_relative is not None and abs(energy_drift_relative) < 1e-4")

# Gravity deposition of 10^4 balls to an unbalanced-force ratio of 1e-5: the floor carries the
# whole weight (the x axis is periodic, there are no side walls). At ratio 1e-5 the mean
# unbalanced force is 1e-5 of the mean contact force, so the floor reaction differs from the
# weight by far less than the 1e-3 the issue asks for.
cairn_case(deposition verification/deposition.prm NP 2
  CHECK "converged" "floor_reaction_relative_error < 1e-3" "balls == 10000")

# The same with a servo wall pressing on top with 2 kPa (REFERENCE.md 3.2): the servo holds its
# target, and the floor carries weight + top force; a smaller deposit (5000 balls) to save time.
cairn_case(deposition_servo verification/deposition.prm NP 2
  SET "Deposition/rows=25" "Deposition/top stress=2000"
  CHECK "converged" "floor_reaction_relative_error < 1e-3"
        "abs(top_wall_force_N/top_wall_target_N - 1) < 1e-3")

# 1 rank against 2 ranks: a dense, colliding, frictional assembly, 10^4 steps. The issue asks
# for 1e-12 relative; the engine is built to be bitwise identical (dem/forces.h).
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

# The seed paper's relaxation test (Kelvin, issue 3). Exponential update: exact for a held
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
# >>> viscoelastic sweep and pile (issue 3, items 4 and 6)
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
# <<< viscoelastic sweep and pile

# ------------------------------------------------------------------ bonded-particle rock
# Elastic bonded lattice (unbreakable bonds) against the closed-form lattice moduli
# (REFERENCE.md 3.3). The issue allows 2 %; the discrete answer is exact for an affine field,
# up to the geometric nonlinearity O(eps) = 1e-4 and the residual imbalance (ratio 1e-7):
# 2e-3 is checked. With k_n = k_s the closed form has nu = 0: checked absolutely.
cairn_case(bonded_lattice verification/bonded_lattice.prm
  CHECK "youngs_modulus_relative_error < 2e-3" "abs(poisson_ratio_2d) < 2e-3"
        "abs(youngs_modulus_2d_closed_form_GPa - 2*math.sqrt(3)*4e10*8e10/(3*4e10+4e10)/1e9) < 1e-9")
cairn_case(bonded_lattice_ks verification/bonded_lattice.prm
  SET "Contact/shear stiffness=5e9" "Bonds/stiffness ratio=2.5"
  CHECK "youngs_modulus_relative_error < 2e-3" "poisson_ratio_relative_error < 2e-3")
# Contact bonds (PFC's contact-bond model) on the same lattice, in tension: the pairs are the
# contact springs alone (k_n = 2e10, k_s = 5e9), held together by the bonds; the closed form
# with those stiffnesses (same tolerance as above; measured 1.2e-4 and 1e-4). Without the bonds
# the lattice would come apart under this strain.
cairn_case(bonded_lattice_contact_tension verification/bonded_lattice.prm
  SET "Bonds/type=contact" "Lattice/strain=1e-4" "Contact/shear stiffness=5e9"
  CHECK "youngs_modulus_relative_error < 2e-3" "poisson_ratio_relative_error < 2e-3"
        "abs(youngs_modulus_2d_closed_form_GPa - 2*math.sqrt(3)*2e10*2.5e10/(3*2e10+5e9)/1e9) < 1e-9")

# A small specimen (10 x 20 mm, Lac du Bonnet micro-parameters, floaters kept and grown to
# touch as the case does) made once and saved; the lab tests load it. Genesis checks: a packed,
# bonded specimen whose interior (the central 80 %, away from the walls' looser layer) has the
# porosity of jammed frictionless polydisperse discs, 0.16 (O'Hern et al. 2003; the case's
# target), within 0.02 (the finite-size scatter of ~400 discs is about 0.01, unit test
# PeriodicGenesis); with the floaters removed, as before session 9, it was 0.19 on this seed.
set(_spec ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_specimen/specimen.csv)
cairn_case(lab_specimen lab/uniaxial.prm
  SET "Specimen/width=0.01" "Specimen/height=0.02" "Specimen/save to=specimen.csv"
  CHECK "porosity < 0.3" "abs(interior_porosity - 0.16) < 0.02" "balls > 300" "ucs_MPa > 0"
        "cracks_tension > 0")
# A genesis the chunked radius servo cannot finish (one of the reproducers of the failure
# "the mean stress is still 24.7 % off the isotropic stress after 660000 steps"): its
# frictionless packing holds the stress only dynamically and unjams at rest. The fallback
# (RadiusServo::settle, dem/lab/genesis.cc) jams it by growth and unloads it quasi-statically
# to the target. Checks: a specimen made and bonded, and the mean wall stress it ends with
# within 5 % of the isotropic stress set here (0.1 MPa, an input): 5 % is
# Specimen/stress tolerance, the criterion the genesis itself must meet at rest (a mean stress
# farther off is an error, not a specimen). The reproducer's floaters are removed, as when it
# was found (the unjamming followed their removal).
cairn_case(lab_genesis_at_rest lab/uniaxial.prm
  SET "Specimen/width=0.01" "Specimen/height=0.02" "Specimen/seed=3" "Bonds/seed=13"
      "Specimen/floaters=remove"
      "Bonds/stiffness ratio=1.0" "Contact/shear stiffness=6.2e10"
      "Specimen/isotropic stress=0.1e6" "Specimen/stress tolerance=0.05"
  CHECK "balls > 300" "porosity < 0.3" "bonds_installed > 1.5*balls"
        "abs(genesis_mean_stress_MPa / 0.1 - 1) < 0.05" "ucs_MPa > 0")
cairn_case(lab_uniaxial_1rank lab/uniaxial.prm SET "Specimen/load from=${_spec}")
cairn_case(lab_uniaxial_2ranks lab/uniaxial.prm NP 2 SET "Specimen/load from=${_spec}")
cairn_case(lab_uniaxial_half_speed lab/uniaxial.prm
  SET "Specimen/load from=${_spec}" "Test/platen speed=0.025")
cairn_case(lab_brazilian lab/brazilian.prm SET "Specimen/load from=${_spec}"
  CHECK "tensile_strength_MPa > 0" "cracks_tension > 0")
# The same specimen with contact bonds instead of parallel bonds: it fails in both modes, and
# 1 and 2 ranks break the same bonds (compared below).
cairn_case(lab_contact_bonds_1rank lab/uniaxial.prm
  SET "Specimen/load from=${_spec}" "Bonds/type=contact"
  CHECK "bond_type == 'contact'" "cracks_tension > 0" "cracks_shear > 0" "ucs_MPa > 0")
cairn_case(lab_contact_bonds_2ranks lab/uniaxial.prm NP 2
  SET "Specimen/load from=${_spec}" "Bonds/type=contact")
# The DEM's moduli against a static linear solve of the same bonded network (independent:
# linear algebra instead of dynamic relaxation; tests/regression/bonded_network.py), on the same
# specimen with contact friction 100 so that nothing slips (slip is not linear). Contacts that
# the load opens lose their springs in both. Tolerances 3 % on E and 0.015 on nu: over three
# specimens (seeds 1-3, floaters removed) the largest differences were 1.9 % and 0.008; on the
# specimen with its floaters kept (session 9) -0.25 % and -0.003 (the DEM fits 10-50 % of
# the peak, over which a few per cent of the contacts still open or close; the solve takes
# them at one strain). A kinematic error in the bonds or contacts shows far beyond that: with
# every contact kept closed nu is 0.24 instead of 0.29.
cairn_case(lab_uniaxial_no_slip lab/uniaxial.prm
  SET "Specimen/load from=${_spec}" "Contact/friction=100")
add_test(NAME lab_uniaxial.linear_network
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/bonded_network.py
          ${_spec} ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_uniaxial_no_slip/summary.json
          --e-rtol 0.03 --nu-atol 0.015)
set_tests_properties(lab_uniaxial.linear_network PROPERTIES
  FIXTURES_REQUIRED "lab_specimen;lab_uniaxial_no_slip")
# Biaxial compression of the same specimen at 10 MPa confinement (set here: the bound below
# uses it). Mohr-Coulomb with any friction angle phi >= 0 gives
# sigma1 = sigma_c + sigma3 tan^2(45 + phi/2) >= sigma_c + sigma3: the peak must exceed the
# uniaxial one by at least the confinement (a servo that let the side walls go, or a
# confinement not applied, fails it: its peak is the uniaxial one); the wall-based measures
# are written.
cairn_case(lab_biaxial lab/biaxial.prm SET "Specimen/load from=${_spec}" "Test/confinement=10e6"
  CHECK "peak_stress_MPa > 0" "poisson_ratio_walls > 0" "youngs_modulus_platens_GPa > 0")
add_test(NAME lab_biaxial.mohr_coulomb_bound
  COMMAND ${Python3_EXECUTABLE} -c
    "import json,sys; u=json.load(open(sys.argv[1]))['ucs_MPa']; b=json.load(open(sys.argv[2]))['peak_stress_MPa']; print('uniaxial', u, 'biaxial', b, 'bound', u + 10); sys.exit(0 if b >= u + 10 else 1)"
    ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_uniaxial_1rank/summary.json
    ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_biaxial/summary.json)
set_tests_properties(lab_biaxial.mohr_coulomb_bound PROPERTIES
  FIXTURES_REQUIRED "lab_uniaxial_1rank;lab_biaxial")
# The calibrated Lac du Bonnet set (cases/lab/ldb_calibrated.prm, calibrated on 31.7 x 63.4 mm
# specimens of 4000 balls made by its own genesis, floaters removed) on a specimen ten times
# smaller that its genesis makes here (a packing the calibration never saw): E, nu and UCS
# within the issue's 15 % of the PFC2D and laboratory values 69 GPa, 0.26, 200 MPa (Potyondy &
# Cundall 2004, REFERENCE.md 5). Seeds 1-3 of this size gave E 64-75 GPa, nu 0.241-0.280, UCS
# 177-195 MPa, the worst -11 % (UCS, seed 1): packing scatter, inside the issue's band. The
# uncalibrated set of uniaxial.prm fails it (nu 0.33). On the packings of uniaxial.prm's genesis
# since session 9 (floaters kept: no holes) the calibrated bonds are too strong (UCS 231 MPa):
# a calibration holds for the genesis it was made with.
cairn_case(lab_ldb_calibrated lab/ldb_calibrated.prm
  SET "Specimen/width=0.01" "Specimen/height=0.02"
  CHECK "abs(youngs_modulus_GPa / 69 - 1) < 0.15" "abs(poisson_ratio / 0.26 - 1) < 0.15"
        "abs(ucs_MPa / 200 - 1) < 0.15")
foreach(t lab_uniaxial_1rank lab_uniaxial_2ranks lab_uniaxial_half_speed lab_brazilian
          lab_contact_bonds_1rank lab_contact_bonds_2ranks lab_uniaxial_no_slip lab_biaxial)
  set_property(TEST ${t}.run APPEND PROPERTY FIXTURES_REQUIRED lab_specimen)
endforeach()
# The seed material (Table 2, radii in [0.16, 0.24] m) on the periodic-cell genesis the tunnel
# uses (8 x 16 m, two copies of an 8 m cell; the shipped case makes a 16 x 32 m specimen within
# walls): a tiled, cut and seated specimen that is bonded and fails. The packing's porosity: the
# frictionless jamming porosity of polydisperse discs is about 0.16 (O'Hern et al. 2003); the
# floaters are kept (session 9), and removed they added up to 0.04 (unit test PeriodicGenesis):
# below 0.21 either way.
cairn_case(lab_seed_periodic lab/seed_uniaxial.prm
  SET "Specimen/genesis=periodic" "Specimen/width=8" "Specimen/height=16" "Specimen/cell size=8"
      "Test/platen speed=0.1"
  CHECK "genesis == 'periodic'" "porosity < 0.21" "ucs_MPa > 0" "cracks_tension > 0"
        "bonds_installed > 1.5*balls")
set(_cmp ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/compare_summaries.py)
# The same seed and specimen on 1 and 2 ranks: the same cracks (the run is bitwise identical).
add_test(NAME lab_uniaxial.ranks_agree
  COMMAND ${_cmp} ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_uniaxial_1rank/summary.json
          ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_uniaxial_2ranks/summary.json
          cracks_tension cracks_shear ucs_MPa)
set_tests_properties(lab_uniaxial.ranks_agree PROPERTIES
  FIXTURES_REQUIRED "lab_uniaxial_1rank;lab_uniaxial_2ranks")
add_test(NAME lab_contact_bonds.ranks_agree
  COMMAND ${_cmp} ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_contact_bonds_1rank/summary.json
          ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_contact_bonds_2ranks/summary.json
          cracks_tension cracks_shear ucs_MPa)
set_tests_properties(lab_contact_bonds.ranks_agree PROPERTIES
  FIXTURES_REQUIRED "lab_contact_bonds_1rank;lab_contact_bonds_2ranks")
# Loading rate (issue 4): halving the platen speed changes the peak by less than 2 %.
add_test(NAME lab_uniaxial.loading_rate
  COMMAND ${_cmp} ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_uniaxial_1rank/summary.json
          ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_uniaxial_half_speed/summary.json ucs_MPa:0.02)
set_tests_properties(lab_uniaxial.loading_rate PROPERTIES
  FIXTURES_REQUIRED "lab_uniaxial_1rank;lab_uniaxial_half_speed")

# ------------------------------------------------------------------ bad input
# Each must exit with code 2 and one line on stderr that names the parameter.
function(cairn_bad_input name pattern)
  add_test(NAME bad_input.${name}
    COMMAND ${CAIRN_EXPECT_ERROR} 2 "${pattern}" -- $<TARGET_FILE:cairn> ${ARGN}
            --output ${CMAKE_CURRENT_BINARY_DIR}/runs/bad_input_${name})
endfunction()
set(_c ${CMAKE_SOURCE_DIR}/cases/verification/collision.prm)
set(_i ${CMAKE_SOURCE_DIR}/cases/verification/incline.prm)
set(_d ${CMAKE_SOURCE_DIR}/cases/verification/deposition.prm)
cairn_bad_input(unknown_parameter "Contact/stiffnes" ${_c} --set "Contact/stiffnes=1")
cairn_bad_input(unknown_subsection "Contakt/normal stiffness" ${_c} --set "Contakt/normal stiffness=1")
cairn_bad_input(malformed_set "--set" ${_c} --set "Contact/normal stiffness")
cairn_bad_input(not_a_number "Contact/normal stiffness" ${_c} --set "Contact/normal stiffness=abc")
cairn_bad_input(negative_stiffness "Contact/normal stiffness" ${_c} --set "Contact/normal stiffness=-1e7")
cairn_bad_input(negative_shear_stiffness "Contact/shear stiffness" ${_c} --set "Contact/shear stiffness=-1")
cairn_bad_input(negative_friction "Contact/friction" ${_c} --set "Contact/friction=-0.1")
cairn_bad_input(negative_radius "Collision/radius 1" ${_c} --set "Collision/radius 1=-0.1")
cairn_bad_input(negative_density "Collision/density" ${_c} --set "Collision/density=-1")
cairn_bad_input(zero_radius "Deposition/minimum radius" ${_d} --set "Deposition/minimum radius=0")
cairn_bad_input(step_above_critical "Time stepping/time step" ${_i} --set "Time stepping/time step=1e-2")
cairn_bad_input(missing_case_file "no_such_case.prm" ${CMAKE_SOURCE_DIR}/cases/no_such_case.prm)
cairn_bad_input(unknown_option "--frobnicate" ${_c} --frobnicate)
cairn_bad_input(damping_above_one "Damping/local damping" ${_c} --set "Damping/local damping=1.5")
add_test(NAME bad_input.unwritable_output
  COMMAND ${CAIRN_EXPECT_ERROR} 2 "--output /proc/cairn-cannot-write-here" --
          $<TARGET_FILE:cairn> ${_c} --output /proc/cairn-cannot-write-here)
cairn_bad_input(ball_outside_domain "outside the domain" ${_c} --set "Collision/domain half width=0.15")
cairn_bad_input(no_balls "no balls" ${_d} --set "Deposition/rows=0")
set(_k ${CMAKE_SOURCE_DIR}/cases/verification/kelvin_relaxation.prm)
cairn_bad_input(negative_kelvin_dashpot "Contact/Viscoelastic/Normal/C_k" ${_k}
  --set "Contact/Viscoelastic/Normal/C_k=-1")
# The blow-up guard: a step 3.3 times the critical-step estimate (allowed explicitly) makes the
# lattice unstable within a few steps; the run must stop with one line naming the step and the
# ball, exit code 1.
add_test(NAME guard.unstable_step
  COMMAND ${CAIRN_EXPECT_ERROR} 1 "moved" -- $<TARGET_FILE:cairn>
          ${CMAKE_SOURCE_DIR}/cases/bench/lattice.prm --set "Time stepping/time step=1e-4"
          --set "Time stepping/allow above critical=true" --set "Lattice/balls=2000"
          --set "Lattice/steps=5000" --output ${CMAKE_CURRENT_BINARY_DIR}/runs/guard_unstable)
cairn_bad_input(unknown_model "Contact/model" ${_k} --set "Contact/model=maxwell")
# The coupled tunnel's far field must hold the particle zone and its band: at the main job's
# load the pre-analysis zone and band reach r = 29.6 m, so a 58 m far field is refused (before
# any genesis: a second).
set(_tun ${CMAKE_SOURCE_DIR}/cases/tunnel.prm)
cairn_bad_input(far_field_inside_zone "Tunnel/far field width" ${_tun}
  --set "Tunnel/far field width=58")
# Settings under which the tunnel used to run with a meaningless reading or never settle
# (session 13): a failure density of 0 fails every window and one above 1 none; a ratio or
# anchor tolerance of 0 is never met, so every stage runs to its step limit; a maximum stage
# length below the minimum; the periodic cell's own check named the lab's Specimen/width.
cairn_bad_input(tunnel_failure_density_zero "Tunnel/failure density: must be in (0, 1]" ${_tun}
  --set "Tunnel/failure density=0")
cairn_bad_input(tunnel_failure_density_above_one "Tunnel/failure density: must be in (0, 1]" ${_tun}
  --set "Tunnel/failure density=2")
cairn_bad_input(tunnel_ratio_tolerance "Tunnel/ratio tolerance: must be positive" ${_tun}
  --set "Tunnel/ratio tolerance=0")
cairn_bad_input(tunnel_anchor_tolerance "Tunnel/anchor tolerance: must be positive" ${_tun}
  --set "Tunnel/anchor tolerance=0")
cairn_bad_input(tunnel_stage_steps "Tunnel/maximum stage steps: must not be below" ${_tun}
  --set "Tunnel/maximum stage steps=10")
cairn_bad_input(tunnel_negative_margin "Tunnel/margin: must not be negative" ${_tun}
  --set "Tunnel/margin=-2")
cairn_bad_input(tunnel_initiation_fraction "Tunnel/initiation fraction: must be in (0, 1]" ${_tun}
  --set "Tunnel/initiation fraction=0")
cairn_bad_input(tunnel_cell_size "Specimen/cell size: the container must be at least 6 maximum radii wide" ${_tun}
  --set "Specimen/cell size=0.5")
set(_lab_u ${CMAKE_SOURCE_DIR}/cases/lab/uniaxial.prm)
# The lab refused these only at bond installation or at the save, after its genesis (minutes
# for the shipped specimens); now before it.
cairn_bad_input(lab_bond_stiffness_ratio "Bonds/stiffness ratio: must be positive" ${_lab_u}
  --set "Bonds/stiffness ratio=-1")
cairn_bad_input(lab_shear_strength_std "Bonds/shear strength std: must not be negative" ${_lab_u}
  --set "Bonds/shear strength std=-5")
cairn_bad_input(lab_stress_tolerance "Specimen/stress tolerance: must be positive" ${_lab_u}
  --set "Specimen/stress tolerance=0")
cairn_bad_input(lab_save_to_folder "Specimen/save to: cannot create the folder" ${_lab_u}
  --set "Specimen/save to=${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt/specimen.csv")
# At sigma_max/sigma_c = 1.62 the in-situ sigma1 - sigma3 (13.2 MPa) is within 3 % of the
# crack-initiation level (sigma_c/3 = 13.6 MPa): the Kirsch field exceeds it out to where the
# pre-analysis stops (6 a), and the run says the zone is that wide only because of it (the
# 100 m far field then stops the run at once). At the main job's load (zone to 26.15 m) it must
# not say so.
add_test(NAME tunnel_zone.capped_warning
  COMMAND $<TARGET_FILE:cairn> ${_tun} --set "Tunnel/sigma_max over sigma_c=1.62"
          --set "Tunnel/far field width=100"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_zone_capped)
set_tests_properties(tunnel_zone.capped_warning PROPERTIES
  PASS_REGULAR_EXPRESSION "particle zone r < 80[.0]* m.*warning: the elastic sigma1 - sigma3 exceeds the crack-initiation level.*out to 6 a")
add_test(NAME tunnel_zone.no_warning_below
  COMMAND $<TARGET_FILE:cairn> ${_tun} --set "Tunnel/far field width=58"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_zone_below)
set_tests_properties(tunnel_zone.no_warning_below PROPERTIES
  PASS_REGULAR_EXPRESSION "particle zone r < 26.15[0]* m"
  FAIL_REGULAR_EXPRESSION "where the pre-analysis stops")
# >>> reproducibility (issue 7, item 3)
# The same case on the same rank count twice: the DEM must give bitwise identical balls
# (tolerance 0, and the CSV rows must be equal as text). The first run is mpi_gas_2ranks above.
cairn_case(mpi_gas_2ranks_repeat verification/mpi_gas.prm NP 2)
add_test(NAME reproducibility.mpi_gas_2ranks_twice
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/compare_balls.py
          ${CMAKE_CURRENT_BINARY_DIR}/runs/mpi_gas_2ranks/balls.csv
          ${CMAKE_CURRENT_BINARY_DIR}/runs/mpi_gas_2ranks_repeat/balls.csv 0)
set_tests_properties(reproducibility.mpi_gas_2ranks_twice PROPERTIES
  FIXTURES_REQUIRED "mpi_gas_2ranks;mpi_gas_2ranks_repeat"
  PASS_REGULAR_EXPRESSION "bitwise identical: True" FAIL_REGULAR_EXPRESSION "FAIL")
# What summary.json records to reproduce a run: every parameter (here the seed), the rank
# count, the compiler and the git revision (12 hex digits, "-dirty" for local changes; only
# "unknown" outside a git checkout).
if(EXISTS ${CMAKE_SOURCE_DIR}/.git)
  set(_rev_check "git_revision.replace('-dirty', '').strip('0123456789abcdef') == ''"
                 "git_revision[11:12] != ''")
else()
  set(_rev_check "git_revision != ''")
endif()
add_test(NAME reproducibility.summary_records
  COMMAND ${CAIRN_CHECK} ${CMAKE_CURRENT_BINARY_DIR}/runs/mpi_gas_2ranks_repeat/summary.json
          "ranks == 2" "parameters['Gas']['seed'] == '3'" "scene == 'gas'"
          "parameters['Contact']['normal stiffness'] == '1e7'"
          "compiler.startswith('gcc ') or compiler.startswith('clang ')" ${_rev_check})
set_tests_properties(reproducibility.summary_records PROPERTIES
  FIXTURES_REQUIRED mpi_gas_2ranks_repeat)
# <<< reproducibility

# >>> output paths (issue 7, item 4)
# An output folder that cannot be written (below a file; read-only file system; full disk)
# stops before the run with exit code 2 and one line naming --output. The read-only and
# full-disk checks mount small tmpfs folders and run only as root (skipped otherwise, with a
# note in the output).
add_test(NAME bad_input.output_paths
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/check_output_paths.py
          $<TARGET_FILE:cairn> ${CMAKE_SOURCE_DIR}/cases/verification/collision.prm)
# <<< output paths

# >>> fuzz (issue 7, item 4)
# Seeded random mutations of the shipped case files (cases/**/*.prm) and of --set arguments,
# each run through the real executable: every run must end with exit 0, or 1/2 and one line
# "cairn: error: ...", never a crash, sanitizer report, hang or multi-line stderr. Bounded form:
# 60 mutants, seed 1, 2 at a time (about 1.5 s each: MPI start-up dominates). The long form:
#   tests/fuzz/fuzz_prm.py --cairn build/cairn --minutes 30 --seed N --jobs 2
add_test(NAME fuzz.prm_bounded
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_prm.py
          --cairn $<TARGET_FILE:cairn> --count 60 --seed 1 --jobs 2 --timeout 60)
set_tests_properties(fuzz.prm_bounded PROPERTIES PROCESSORS 2 TIMEOUT 600
  ENVIRONMENT "${CAIRN_MPI_ENV}")
# <<< fuzz
# >>> hard cases (issue 8; cases/hard/README.md)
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
# platen forces are carried by the slow, quasi-static contact modes: the issue asks 1 %.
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
# "Unguarded": both the impact guard and the overlap guard (issue 7) off.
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
# bonds' strain energy, within 2 % (the issue) at every record once the platens have done 1 %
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
# balance, now with the contact springs' energy handed from the bond to the contact at each
# break (measured 0.26 %; before the broken pair got its contact force in the break step, 6.9 %).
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
# <<< hard cases

# >>> coupling (issue 6)
# Patch test (REFERENCE.md 6 test 2): a linear elastic bonded lattice tied to the far field at
# the uniform in-situ stress, no hole. References: the applied stress. Tolerance 2 % (the issue);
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
# measurement region, against Kirsch at their centres) within 10 % at both: the issue's bound.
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
# The coupled tunnel with bond failure on 1 and 2 ranks (issue 6, item 7): a small zone
# (r < 18 m), two stages, a weaker rock (bond strengths 12 MPa instead of 30, so that the wall
# fails at sigma_max/sigma_c = 1 of the seed material: ~150 cracks, r_f/a ~ 1.2). The DEM is
# the same on any rank count to the last bit (fixed-point Love-Weber sums; the far field's
# displacements handed to the balls rounded to 1e-10 m, coupling/README.md), so 1 rank, 2 ranks
# and 2 ranks again give byte-identical cracks.csv; the issue's bounds (crack count within 2 %,
# r_f/a within 0.05 a) follow and are checked as well. The in-situ stress is pinned at
# sigma1/sigma3 = 10.64/5.32 MPa (Tunnel/sigma_c = 26.6 MPa, the rough-ended specimen's UCS
# before session 6), and the cell's floaters are removed as before session 9: the tests need a
# failing case, not a calibrated one.
set(_tun SET "Tunnel/zone radius=18" "Tunnel/stages=2" "Bonds/tensile strength mean=12e6"
             "Bonds/shear strength mean=12e6" "Tunnel/sigma_c=26.6e6" "Specimen/floaters=remove")
cairn_case(tunnel_small_1rank tunnel.prm ${_tun})
cairn_case(tunnel_small_2ranks tunnel.prm NP 2 ${_tun})
cairn_case(tunnel_small_2ranks_repeat tunnel.prm NP 2 ${_tun})
add_test(NAME reproducibility.tunnel_2ranks_twice
  COMMAND ${CMAKE_COMMAND} -E compare_files
          ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_2ranks/cracks.csv
          ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_2ranks_repeat/cracks.csv)
set_tests_properties(reproducibility.tunnel_2ranks_twice PROPERTIES
  FIXTURES_REQUIRED "tunnel_small_2ranks;tunnel_small_2ranks_repeat")
add_test(NAME coupling.tunnel_1_vs_2_ranks_bitwise
  COMMAND ${CMAKE_COMMAND} -E compare_files
          ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_1rank/cracks.csv
          ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_2ranks/cracks.csv)
set_tests_properties(coupling.tunnel_1_vs_2_ranks_bitwise PROPERTIES
  FIXTURES_REQUIRED "tunnel_small_1rank;tunnel_small_2ranks")
add_test(NAME coupling.tunnel_1_vs_2_ranks
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/compare_summaries.py
          ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_1rank/summary.json
          ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_2ranks/summary.json
          cracks_total:0.02 depth_of_failure_ratio:0.025 dem_balls)
set_tests_properties(coupling.tunnel_1_vs_2_ranks PROPERTIES
  FIXTURES_REQUIRED "tunnel_small_1rank;tunnel_small_2ranks")
add_test(NAME coupling.tunnel_has_cracks
  COMMAND ${CAIRN_CHECK} ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_2ranks/summary.json
          "cracks_total > 50" "depth_of_failure_ratio > 1.05" "dem_balls > 5000")
set_tests_properties(coupling.tunnel_has_cracks PROPERTIES FIXTURES_REQUIRED tunnel_small_2ranks)
# The depth of failure read again from the run's own files by an independent implementation
# of the README's definition (tests/regression/depth_of_failure.py: the same windows, threshold
# and bridging, from cracks.csv and the summary's bond count); tolerance 1e-9 a, the same
# arithmetic on positions stored to 9 digits (a crack within 1e-8 m of a window edge would show
# as a whole step, 0.004 a). Then the finished run, copied, is resumed from its last checkpoint
# with Tunnel/failure density = 0.3 (Scene::reading_parameters: the only entries that may
# differ on --resume): the resume is accepted, cracks.csv stays byte-identical (nothing is
# re-run) and the new depth is the independent reading at 0.3 (1.07 a here against 1.28 a at
# 0.1, so a resume that kept the checkpoint's threshold fails the comparison).
add_test(NAME tunnel_depth.reread_independently
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/depth_of_failure.py
          ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_1rank)
set_tests_properties(tunnel_depth.reread_independently PROPERTIES FIXTURES_REQUIRED tunnel_small_1rank)
set(_reread ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_1rank_reread)
add_test(NAME tunnel_depth.copy_run
  COMMAND ${Python3_EXECUTABLE} -c "import shutil, sys; shutil.rmtree(sys.argv[2], True); shutil.copytree(sys.argv[1], sys.argv[2])"
          ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_1rank ${_reread})
set_tests_properties(tunnel_depth.copy_run PROPERTIES FIXTURES_REQUIRED tunnel_small_1rank
  FIXTURES_SETUP tunnel_reread_copy)
cairn_set_options(_tun_sets ${_tun})
add_test(NAME tunnel_depth.resume_with_other_threshold
  COMMAND $<TARGET_FILE:cairn> ${CMAKE_SOURCE_DIR}/cases/tunnel.prm ${_tun_sets}
          --set "Tunnel/failure density=0.3" --resume ${_reread})
set_tests_properties(tunnel_depth.resume_with_other_threshold PROPERTIES
  ENVIRONMENT "${CAIRN_MPI_ENV}" FIXTURES_REQUIRED tunnel_reread_copy FIXTURES_SETUP tunnel_reread
  PASS_REGULAR_EXPRESSION "resuming with Tunnel/failure density = 0.3 \\(the run used 0.1\\)")
add_test(NAME tunnel_depth.resume_keeps_cracks
  COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_1rank/cracks.csv
          ${_reread}/cracks.csv)
set_tests_properties(tunnel_depth.resume_keeps_cracks PROPERTIES FIXTURES_REQUIRED tunnel_reread)
add_test(NAME tunnel_depth.resume_reads_new_threshold
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/depth_of_failure.py ${_reread}
          --density 0.3)
set_tests_properties(tunnel_depth.resume_reads_new_threshold PROPERTIES FIXTURES_REQUIRED tunnel_reread)
# The same with the stage limit cut to 4000 steps: its last stage breaks bonds for thousands
# of steps more (153 cracks over about 16 000 steps on this machine kind), so the run must say
# that it ended unsettled (r_f/a a lower bound) instead of reporting it as a result.
cairn_case(tunnel_stage_limit tunnel.prm ${_tun} "Tunnel/maximum stage steps=4000"
  CHECK "excavation_converged == False" "stages_not_converged >= 1")
# Kill and resume of the coupled tunnel (issue 7, item 1): checkpoints at the end of the
# excavation set-up and of every stage; killed (SIGKILL) at a random moment after the first,
# resumed: cracks.csv and stages.csv byte-identical, summary.json equal except wall time,
# checkpoint counts and peak memory (a resumed run skips the set-up). SIGTERM: the run stops
# at the next exchange with one line naming the last checkpoint (the end of the previous
# stage), exit 3; resumed, bitwise identical. On 1 and 2 ranks (a resume from the end of
# stage 2 on 2 ranks once diverged: refresh_forces() put the kept velocities back by slot
# after the pending rebuild of the restart had renumbered the balls; now by ball id).
# The far field's own results in summary.json (the elastic reference of the same box,
# elastic_box_convergence_*, and the far-field stress in the band, in_situ_band_stress_*) are
# not DEM state: on 2 ranks they can differ in the last 1-2 bits between two runs, resumed or
# not (2 of 10 uninterrupted runs; more often with other tests beside them; once in CI,
# in_situ_band_stress_scatter in tunnel_sigterm_2ranks, session 13). The cause lies in the
# parallel far field (its direct solve or its point evaluation across ranks, not pinned down),
# and the DEM does not see it (the displacements reach the balls rounded to 1e-10 m). So they
# are compared to 1e-12 relative (round-off 1e-16 times a condition number up to 1e4),
# everything else bitwise.
set(_krt ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/kill_and_resume.py
         --cairn $<TARGET_FILE:cairn> --mpiexec ${MPIEXEC_EXECUTABLE}
         --case ${CMAKE_SOURCE_DIR}/cases/tunnel.prm --files cracks.csv,stages.csv
         --ignore peak_memory_bytes --ignore bytes_per_ball
         --rtol elastic_box_convergence_crown_m=1e-12 --rtol elastic_box_convergence_sidewall_m=1e-12
         --rtol in_situ_band_stress_error=1e-12 --rtol in_situ_band_stress_scatter=1e-12
         --set "Tunnel/zone radius=18" --set "Tunnel/stages=3" --set "Tunnel/sigma_c=26.6e6"
         --set "Bonds/tensile strength mean=12e6" --set "Bonds/shear strength mean=12e6"
         --set "Specimen/floaters=remove")
add_test(NAME checkpoint.tunnel_kill_1rank
  COMMAND ${_krt} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_kill_1rank --seed 8)
add_test(NAME checkpoint.tunnel_sigterm_1rank
  COMMAND ${_krt} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_sigterm_1rank --seed 10
          --signal TERM)
add_test(NAME checkpoint.tunnel_kill_2ranks
  COMMAND ${_krt} --np 2 --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_kill_2ranks --seed 3)
add_test(NAME checkpoint.tunnel_sigterm_2ranks
  COMMAND ${_krt} --np 2 --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_sigterm_2ranks
          --seed 10 --signal TERM)
set_tests_properties(checkpoint.tunnel_kill_1rank checkpoint.tunnel_sigterm_1rank
                     checkpoint.tunnel_kill_2ranks checkpoint.tunnel_sigterm_2ranks PROPERTIES
  ENVIRONMENT "${CAIRN_MPI_ENV}" TIMEOUT 900
  PASS_REGULAR_EXPRESSION "bitwise identical: True" FAIL_REGULAR_EXPRESSION "FAIL")
set_tests_properties(checkpoint.tunnel_kill_2ranks checkpoint.tunnel_sigterm_2ranks PROPERTIES
  PROCESSORS 2)
# <<< coupling
# >>> checkpoint and resume, guards (issue 7, items 1 and 2)
# Kill and resume: the small lab specimen (about 400 balls and 760 bonds) in uniaxial compression, run
# uninterrupted, then again with checkpoints and killed (SIGKILL to the launcher and every
# process below it) at a random moment after the first checkpoint (the seed is printed), then
# resumed: balls.csv (every ball at %.17g), cracks.csv and history.csv must be byte-identical
# and summary.json equal except wall time and checkpoint counts. Tolerance: none (bitwise).
# 1 rank at a quarter of the platen speed (more steps, a wider window for the kill); 2 ranks
# at the default speed for SIGKILL (MPI start-up and the 2-rank exchange dominate there), at a
# quarter of it for SIGTERM (at the default speed the run can end between the signal reaching
# mpirun and reaching the ranks).
set(_kr ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/kill_and_resume.py
        --cairn $<TARGET_FILE:cairn> --mpiexec ${MPIEXEC_EXECUTABLE}
        --case ${CMAKE_SOURCE_DIR}/cases/lab/uniaxial.prm --set "Specimen/load from=${_spec}")
add_test(NAME checkpoint.kill_resume_1rank
  COMMAND ${_kr} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/kill_resume_1rank --seed 1
          --set "Test/platen speed=0.0125")
add_test(NAME checkpoint.kill_resume_2ranks
  COMMAND ${_kr} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/kill_resume_2ranks --seed 2 --np 2
          --interval-steps 1000)
# SIGTERM: a final checkpoint at the next safe point, exit code 3 (Open MPI's mpirun, itself
# signalled, reports 1), status "interrupted" in summary.json; the resumed run ends bitwise
# identical to the uninterrupted one.
add_test(NAME checkpoint.sigterm_1rank
  COMMAND ${_kr} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/sigterm_1rank --seed 3 --signal TERM
          --set "Test/platen speed=0.0125")
add_test(NAME checkpoint.sigterm_2ranks
  COMMAND ${_kr} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/sigterm_2ranks --seed 4 --np 2
          --signal TERM --interval-steps 1000 --set "Test/platen speed=0.0125")
# The latest checkpoint corrupt (cut in half): the resume warns and uses checkpoint.1.bin.
add_test(NAME checkpoint.corrupt_latest
  COMMAND ${_kr} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/corrupt_latest --seed 5
          --corrupt-latest --set "Test/platen speed=0.0125")
# A checkpoint written by another revision of cairn (its header's revision rewritten): the resume
# warns in one line (defaults may have changed unseen) and ends bitwise identical; the other
# tests check that a checkpoint of the same build gets no such line.
add_test(NAME checkpoint.other_revision
  COMMAND ${_kr} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/other_revision --seed 6
          --other-revision --set "Test/platen speed=0.0125")
# Contact bonds: their pairs are out of the contact list while intact and join it after a
# break, so a checkpoint holds a contact list that is not the candidates' (restored by key).
add_test(NAME checkpoint.kill_resume_contact_bonds_2ranks
  COMMAND ${_kr} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/kill_resume_contact_bonds_2ranks
          --seed 7 --np 2 --interval-steps 1000 --set "Bonds/type=contact")
set_tests_properties(checkpoint.kill_resume_contact_bonds_2ranks PROPERTIES PROCESSORS 2)
foreach(t kill_resume_1rank kill_resume_2ranks sigterm_1rank sigterm_2ranks corrupt_latest
          other_revision kill_resume_contact_bonds_2ranks)
  set_tests_properties(checkpoint.${t} PROPERTIES FIXTURES_REQUIRED lab_specimen
    FIXTURES_SETUP checkpoint_${t} ENVIRONMENT "${CAIRN_MPI_ENV}" TIMEOUT 900
    PASS_REGULAR_EXPRESSION "bitwise identical: True" FAIL_REGULAR_EXPRESSION "FAIL")
endforeach()
set_tests_properties(checkpoint.kill_resume_2ranks checkpoint.sigterm_2ranks PROPERTIES
  PROCESSORS 2)
# The simple scene: a gravity deposition of 400 balls under a servo lid (2 kPa) in a box that
# is periodic in x, to an unbalanced-force ratio of 1e-5 (about 48 000 steps): periodic
# ghosts, migration and the servo state cross the cut. 1 and 2 ranks, bitwise.
set(_krd ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/kill_and_resume.py
         --cairn $<TARGET_FILE:cairn> --mpiexec ${MPIEXEC_EXECUTABLE}
         --case ${CMAKE_SOURCE_DIR}/cases/verification/deposition.prm --files balls.csv,history.csv
         --interval-steps 5000 --set "Deposition/columns=40" --set "Deposition/rows=10"
         --set "Deposition/top stress=2000")
add_test(NAME checkpoint.deposition_kill_1rank
  COMMAND ${_krd} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/deposition_kill_1rank --seed 6)
add_test(NAME checkpoint.deposition_kill_2ranks
  COMMAND ${_krd} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/deposition_kill_2ranks --seed 7
          --np 2)
set_tests_properties(checkpoint.deposition_kill_1rank checkpoint.deposition_kill_2ranks
  PROPERTIES ENVIRONMENT "${CAIRN_MPI_ENV}" TIMEOUT 900
  PASS_REGULAR_EXPRESSION "bitwise identical: True" FAIL_REGULAR_EXPRESSION "FAIL")
set_tests_properties(checkpoint.deposition_kill_2ranks PROPERTIES PROCESSORS 2)
# Checkpoints by wall time (every 0.0005 minutes = 30 ms): several are written.
cairn_case(checkpoint_by_minutes verification/deposition.prm
  SET "Deposition/columns=40" "Deposition/rows=10" "Checkpoint/interval minutes=0.0005"
  CHECK "checkpoints_written > 1" "checkpoint_bytes > 10000" "converged")
# Resuming what cannot be resumed: one line naming --resume, exit code 2.
set(_lab ${CMAKE_SOURCE_DIR}/cases/lab/uniaxial.prm)
set(_krun ${CMAKE_CURRENT_BINARY_DIR}/runs/kill_resume_1rank/run)
add_test(NAME bad_input.resume_other_rank_count
  COMMAND ${CAIRN_EXPECT_ERROR} 2 "resume on the same number of ranks" -- $<TARGET_FILE:cairn>
          ${_lab} --set "Specimen/load from=${_spec}" --set "Checkpoint/interval steps=1000"
          --resume ${CMAKE_CURRENT_BINARY_DIR}/runs/kill_resume_2ranks/run)
add_test(NAME bad_input.resume_other_parameters
  COMMAND ${CAIRN_EXPECT_ERROR} 2 "the parameters differ" -- $<TARGET_FILE:cairn>
          ${_lab} --set "Specimen/load from=${_spec}" --set "Test/platen speed=0.05"
          --resume ${_krun})
add_test(NAME bad_input.resume_no_checkpoint
  COMMAND ${CAIRN_EXPECT_ERROR} 2 "--resume" -- $<TARGET_FILE:cairn>
          ${_lab} --set "Specimen/load from=${_spec}"
          --resume ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_specimen)
add_test(NAME bad_input.resume_scene_not_resumable
  COMMAND ${CAIRN_EXPECT_ERROR} 2 "cannot be resumed" -- $<TARGET_FILE:cairn>
          ${CMAKE_SOURCE_DIR}/cases/verification/collision.prm --resume ${_krun})
set_tests_properties(bad_input.resume_other_rank_count PROPERTIES
  FIXTURES_REQUIRED "lab_specimen;checkpoint_kill_resume_2ranks")
set_tests_properties(bad_input.resume_other_parameters PROPERTIES
  FIXTURES_REQUIRED "lab_specimen;checkpoint_kill_resume_1rank")
set_tests_properties(bad_input.resume_no_checkpoint PROPERTIES FIXTURES_REQUIRED lab_specimen)
set_tests_properties(bad_input.resume_scene_not_resumable PROPERTIES
  FIXTURES_REQUIRED checkpoint_kill_resume_1rank)
# Guards (the NaN-force, large-move and overlap guards are also unit tests, test_checkpoint.cc).
# Overlap: two balls meeting at 50 m/s with k_n = 1e7 N/m would overlap by
# v sqrt(m*/k) = 0.10 m = 1.0 R; the run stops when the overlap passes 0.5 R, naming both balls.
add_test(NAME guard.overlap
  COMMAND ${CAIRN_EXPECT_ERROR} 1 "balls 0 and 1 overlap by" -- $<TARGET_FILE:cairn>
          ${_c} --set "Collision/approach speed=50"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/guard_overlap)
cairn_bad_input(overlap_guard "Time stepping/overlap guard" ${_c}
  --set "Time stepping/overlap guard=0")
# A guard mid-run (the overlap guard set to 0.01 R fires at step 10664 of the lab test) leaves
# the last checkpoint (step 10000), a complete history.csv and summary.json (status failed);
# resumed, the run stops at the same step with the same message.
add_test(NAME guard.keeps_checkpoint_and_output
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/guard_keeps_checkpoint.py
          $<TARGET_FILE:cairn> ${_lab} ${CMAKE_CURRENT_BINARY_DIR}/runs/guard_keeps_checkpoint
          "Specimen/load from=${_spec}" "Time stepping/overlap guard=0.01")
set_tests_properties(guard.keeps_checkpoint_and_output PROPERTIES FIXTURES_REQUIRED lab_specimen)
# The far-field guard (issue 7, item 2): a linear solve that does not converge stops the run
# with one line naming the step and the parameter. Standalone far field (Kirsch case, CG with
# BoomerAMG): 3 iterations where ~20 are needed. Coupled tunnel with CG at 60 iterations: the
# band's far field converges within them (installation, in-situ state), the whole-domain
# predictor at the first excavation stage does not (residual 6e-5 against 4e-12 after 60,
# measured: ~100 needed), so the guard fires after the set-up checkpoint: the checkpoint,
# installation.csv and summary.json (status failed) stay readable and a resumed run stops at
# the same step with the same line.
add_test(NAME guard.far_field_not_converged_kirsch
  COMMAND ${CAIRN_EXPECT_ERROR} 1 "Solver/max iterations" -- $<TARGET_FILE:cairn>
          ${CMAKE_SOURCE_DIR}/cases/verification/kirsch.prm --set "Solver/max iterations=3"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/guard_far_field_kirsch)
add_test(NAME guard.far_field_not_converged_tunnel
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/guard_keeps_checkpoint.py
          $<TARGET_FILE:cairn> ${CMAKE_SOURCE_DIR}/cases/tunnel.prm
          ${CMAKE_CURRENT_BINARY_DIR}/runs/guard_far_field_tunnel --history=installation.csv
          "Tunnel/zone radius=18" "Tunnel/stages=3" "Tunnel/far field solver=cg amg"
          "Tunnel/far field max iterations=60" "Specimen/floaters=remove")
set_tests_properties(guard.far_field_not_converged_tunnel PROPERTIES
  PASS_REGULAR_EXPRESSION "guard after resume: the same step and message"
  FAIL_REGULAR_EXPRESSION "FAIL")
# A full disk mid-run (/dev/full behind history.csv or the checkpoint's temporary file): one
# clear line and exit 1 on 1 rank; on 2 ranks rank 0 fails alone and must stop all ranks
# instead of hanging (MPI_Abort after a 10 s grace time).
add_test(NAME output.full_disk
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/full_disk.py
          --cairn $<TARGET_FILE:cairn> --mpiexec ${MPIEXEC_EXECUTABLE}
          --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/full_disk -- ${_lab}
          --set "Specimen/load from=${_spec}")
set_tests_properties(output.full_disk PROPERTIES FIXTURES_REQUIRED lab_specimen PROCESSORS 2
  ENVIRONMENT "${CAIRN_MPI_ENV}" TIMEOUT 600)
# Specimen files with values a hand edit or a corrupt file can get wrong: one line naming the
# ball, exit code 2 (issue 7; written here at configure time).
set(_bs ${CMAKE_CURRENT_BINARY_DIR}/bad_specimens)
set(_bs_head "# cairn specimen\n# box 0 0 0.01 0.02\nid,x,y,radius,mass,inertia\n1,0.004,0.004,0.0004,1.3e-3,1e-10\n")
file(WRITE ${_bs}/nan_radius.csv "${_bs_head}7,0.005,0.005,nan,1.3e-3,1e-10\n")
file(WRITE ${_bs}/negative_radius.csv "${_bs_head}7,0.005,0.005,-0.0004,1.3e-3,1e-10\n")
file(WRITE ${_bs}/zero_mass.csv "${_bs_head}7,0.005,0.005,0.0004,0,1e-10\n")
file(WRITE ${_bs}/nan_inertia.csv "${_bs_head}7,0.005,0.005,0.0004,1.3e-3,nan\n")
file(WRITE ${_bs}/outside_box.csv "${_bs_head}7,0.005,0.03,0.0004,1.3e-3,1e-10\n")
file(WRITE ${_bs}/inverted_box.csv "# cairn specimen\n# box 0 0.02 0.01 0\nid,x,y,radius,mass,inertia\n1,0.004,0.004,0.0004,1.3e-3,1e-10\n")
cairn_bad_input(specimen_nan_radius "ball 7 has radius nan" ${_lab}
  --set "Specimen/load from=${_bs}/nan_radius.csv")
cairn_bad_input(specimen_negative_radius "ball 7 has radius -0.0004" ${_lab}
  --set "Specimen/load from=${_bs}/negative_radius.csv")
cairn_bad_input(specimen_zero_mass "ball 7 has mass 0" ${_lab}
  --set "Specimen/load from=${_bs}/zero_mass.csv")
cairn_bad_input(specimen_nan_inertia "ball 7 has moment of inertia nan" ${_lab}
  --set "Specimen/load from=${_bs}/nan_inertia.csv")
cairn_bad_input(specimen_outside_box "ball 7 at (0.005, 0.03) is outside the box" ${_lab}
  --set "Specimen/load from=${_bs}/outside_box.csv")
cairn_bad_input(specimen_inverted_box "the box must be finite with hi > lo" ${_lab}
  --set "Specimen/load from=${_bs}/inverted_box.csv")
# <<< checkpoint and resume, guards
include(${CMAKE_CURRENT_SOURCE_DIR}/coupling.cmake)
