# Lab tests on a small bonded specimen made once by its genesis (uniaxial, Brazilian,
# biaxial), against independent references: a static linear solve of the same network, the
# Mohr-Coulomb bound, the calibrated set's targets.
# A small specimen (10 x 20 mm, Lac du Bonnet micro-parameters, floaters kept and grown to
# touch as the case does) made once and saved; the lab tests load it. Genesis checks: a packed,
# bonded specimen whose interior (the central 80 %, away from the walls' looser layer) has the
# porosity of jammed frictionless polydisperse discs, 0.16 (O'Hern et al. 2003; the case's
# target), within 0.02 (the finite-size scatter of ~400 discs is about 0.01, unit test
# PeriodicGenesis); with the floaters removed it is 0.19 on this seed.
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
# farther off is an error, not a specimen). The reproducer's floaters are removed (the
# unjamming follows their removal).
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
# specimen with its floaters kept -0.25 % and -0.003 (the DEM fits 10-50 % of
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
# within 15 % of the PFC2D and laboratory values 69 GPa, 0.26, 200 MPa (Potyondy &
# Cundall 2004, REFERENCE.md 5). Seeds 1-3 of this size gave E 64-75 GPa, nu 0.241-0.280, UCS
# 177-195 MPa, the worst -11 % (UCS, seed 1): packing scatter, inside the 15 % band. The
# uncalibrated set of uniaxial.prm fails it (nu 0.33). On the packings of uniaxial.prm's genesis
# (floaters kept: no holes) the calibrated bonds are too strong (UCS 231 MPa): a calibration
# holds for the genesis it was made with.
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
# floaters are kept, and removed they add up to 0.04 (unit test PeriodicGenesis):
# below 0.21 either way.
cairn_case(lab_seed_periodic lab/seed_uniaxial.prm
  SET "Specimen/genesis=periodic" "Specimen/width=8" "Specimen/height=16" "Specimen/cell size=8"
      "Test/platen speed=0.1"
  CHECK "genesis == 'periodic'" "porosity < 0.21" "ucs_MPa > 0" "cracks_tension > 0"
        "bonds_installed > 1.5*balls")
# The same seed and specimen on 1 and 2 ranks: the same cracks (the run is bitwise identical).
cairn_compare_runs(lab_uniaxial.ranks_agree lab_uniaxial_1rank lab_uniaxial_2ranks
  cracks_tension cracks_shear ucs_MPa)
cairn_compare_runs(lab_contact_bonds.ranks_agree lab_contact_bonds_1rank lab_contact_bonds_2ranks
  cracks_tension cracks_shear ucs_MPa)
# Loading rate: halving the platen speed changes the peak by less than 2 %.
cairn_compare_runs(lab_uniaxial.loading_rate lab_uniaxial_1rank lab_uniaxial_half_speed
  ucs_MPa:0.02)
# The flat-jointed granite (cases/lab/granite_uniaxial.prm, docs/lab_calibration.md) on the
# calibration's 15.9 x 31.7 mm specimen, seed 1 (1024 balls), against the Lac du Bonnet
# laboratory values it is calibrated to (REFERENCE.md 5), the moduli read as plane strain
# (REFERENCE.md 3.4). Over the calibration's 5 seeds: UCS 205.6 +- 30 MPa (std 15 %; seeds
# 176-249), E 69.9 +- 2.4 GPa (3.4 %), nu 0.274 +- 0.003. Tolerances: UCS 200 within 25 %
# (1.7 std of one specimen's scatter around a mean 3 % above the target); E 69 GPa within
# 10 % (3 std); nu 0.26 within 0.025 (the mean's measured offset 0.014 plus 3 std). Measured
# on this seed: 206.1 MPa, 71.7 GPa, 0.278. The UCS/BTS target (>= 15) is not met (8.3), so
# not checked. Crack initiation from the crack volumetric strain (cases/scenes/lab_readings.h)
# against the laboratory 0.4-0.5 UCS (Martin & Chandler 1994): over the 5 seeds 0.531 +- 0.049
# UCS, so the band's centre 0.45 within 0.2 (its half-width 0.05 plus 3 std); the readings in
# the laboratory's order: initiation, then the volumetric reversal, then the peak. Measured on
# this seed: 0.495, crack damage 0.866 UCS.
cairn_case(lab_granite_uniaxial lab/granite_uniaxial.prm
  SET "Specimen/width=0.0159" "Specimen/height=0.0317"
  CHECK "bond_type == 'flat joint'" "abs(ucs_MPa / 200 - 1) < 0.25"
        "abs(youngs_modulus_plane_strain_GPa / 69 - 1) < 0.10"
        "abs(poisson_ratio_plane_strain - 0.26) < 0.025" "cracks_tension > 0"
        "abs(crack_initiation_volumetric_MPa / ucs_MPa - 0.45) < 0.2"
        "crack_initiation_volumetric_MPa < crack_damage_stress_MPa < ucs_MPa"
        "volumetric_reversal_before_peak == True")
# Static fatigue by stress corrosion of the parallel bonds (cases/lab/static_fatigue.prm,
# docs/creep.md "Static fatigue"), linear contacts, on the small specimen (UCS 201.3 MPa in
# lab_uniaxial_1rank): held at 0.9 and 0.8 of the UCS (181.1 and 161.0 MPa) both rupture, the
# higher ratio sooner (Potyondy 2007's static-fatigue curve; measured 2.4e3 s and 9.0e4 s);
# held at 0.4 (80.5 MPa) no bond is above the activation stress: nothing corrodes, no crack,
# no rupture in the year of Creep/duration.
foreach(level 0.9:181.1e6 0.8:161.0e6)
  string(REPLACE ":" ";" _l ${level})
  list(GET _l 0 _ratio)
  list(GET _l 1 _stress)
  cairn_case(lab_static_fatigue_${_ratio} lab/static_fatigue.prm
    SET "Specimen/load from=${_spec}" "Test/creep stress=${_stress}"
    CHECK "creep_corroding_bonds_start > 0" "creep_rupture_time_s > 0")
  set_property(TEST lab_static_fatigue_${_ratio}.run APPEND PROPERTY FIXTURES_REQUIRED lab_specimen)
endforeach()
cairn_case(lab_static_fatigue_0.4 lab/static_fatigue.prm
  SET "Specimen/load from=${_spec}" "Test/creep stress=80.5e6"
  CHECK "creep_corroding_bonds_start == 0" "creep_cracks == 0" "creep_rupture_time_s < 0"
        "creep_duration_s > 3e7")
set_property(TEST lab_static_fatigue_0.4.run APPEND PROPERTY FIXTURES_REQUIRED lab_specimen)
add_test(NAME lab_static_fatigue.higher_ratio_fails_sooner
  COMMAND ${Python3_EXECUTABLE} -c
    "import json,sys; a=json.load(open(sys.argv[1]))['creep_rupture_time_s']; b=json.load(open(sys.argv[2]))['creep_rupture_time_s']; print('0.9 UCS', a, 's; 0.8 UCS', b, 's'); sys.exit(0 if 0 < a < b else 1)"
    ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_static_fatigue_0.9/summary.json
    ${CMAKE_CURRENT_BINARY_DIR}/runs/lab_static_fatigue_0.8/summary.json)
set_tests_properties(lab_static_fatigue.higher_ratio_fails_sooner PROPERTIES
  FIXTURES_REQUIRED "lab_static_fatigue_0.9;lab_static_fatigue_0.8")
