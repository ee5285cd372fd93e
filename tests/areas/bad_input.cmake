# Bad input: each must exit with code 2 and one line on stderr that names the parameter.
# Each must exit with code 2 and one line on stderr that names the parameter.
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
cairn_bad_input(negative_kelvin_dashpot "Contact/Viscoelastic/Normal/C_k" ${_k}
  --set "Contact/Viscoelastic/Normal/C_k=-1")
# The blow-up guard: a step 3.3 times the critical-step estimate (allowed explicitly) makes the
cairn_bad_input(unknown_model "Contact/model" ${_k} --set "Contact/model=maxwell")
# The coupled tunnel's far field must hold the particle zone and its band: in the seed
# material (cases/tunnel_seed.prm) at sigma_max/sigma_c = 1 the pre-analysis zone and band reach r = 29.6 m, so a 58 m far field is refused (before
# any genesis: a second).
cairn_bad_input(far_field_inside_zone "Tunnel/far field width" ${_tunnel_prm}
  --set "Tunnel/far field width=58")
# Settings under which the tunnel would give a meaningless reading or never settle: a failure
# density of 0 fails every window and one above 1 none; a ratio or anchor tolerance of 0 is
# never met, so every stage would run to its step limit; a maximum stage length below the
# minimum; a periodic cell too small for its balls, named by its own parameter.
cairn_bad_input(tunnel_failure_density_zero "Tunnel/failure density: must be in (0, 1]" ${_tunnel_prm}
  --set "Tunnel/failure density=0")
cairn_bad_input(tunnel_failure_density_above_one "Tunnel/failure density: must be in (0, 1]" ${_tunnel_prm}
  --set "Tunnel/failure density=2")
cairn_bad_input(tunnel_ratio_tolerance "Tunnel/ratio tolerance: must be positive" ${_tunnel_prm}
  --set "Tunnel/ratio tolerance=0")
cairn_bad_input(tunnel_anchor_tolerance "Tunnel/anchor tolerance: must be positive" ${_tunnel_prm}
  --set "Tunnel/anchor tolerance=0")
cairn_bad_input(tunnel_stage_steps "Tunnel/maximum stage steps: must not be below" ${_tunnel_prm}
  --set "Tunnel/maximum stage steps=10")
cairn_bad_input(tunnel_release "Tunnel/release: must be \"staged\" or \"at once\"" ${_tunnel_prm}
  --set "Tunnel/release=all")
cairn_bad_input(tunnel_stages_at_once "Tunnel/stages: 3 stages with Tunnel/release = at once" ${_tunnel_prm}
  --set "Tunnel/release=at once" --set "Tunnel/stages=3")
cairn_bad_input(tunnel_negative_margin "Tunnel/margin: must not be negative" ${_tunnel_prm}
  --set "Tunnel/margin=-2")
cairn_bad_input(tunnel_initiation_fraction "Tunnel/initiation fraction: must be in (0, 1]" ${_tunnel_prm}
  --set "Tunnel/initiation fraction=0")
cairn_bad_input(tunnel_cell_size "Specimen/cell size: the container must be at least 6 maximum radii wide" ${_tunnel_prm}
  --set "Specimen/cell size=0.5")
# The lab refuses these before its genesis (minutes for the shipped specimens), not at bond
# installation or at the save after it.
cairn_bad_input(lab_bond_stiffness_ratio "Bonds/stiffness ratio: must be positive" ${_lab}
  --set "Bonds/stiffness ratio=-1")
cairn_bad_input(lab_shear_strength_std "Bonds/shear strength std: must not be negative" ${_lab}
  --set "Bonds/shear strength std=-5")
# Flat joints (Bonds/type = flat joint): an interface of 0 elements, or more than the state
# holds (8), and a slit fraction that is not a probability.
cairn_bad_input(lab_flat_joint_elements "Bonds/elements: must be between 1 and 8, got 0" ${_lab}
  --set "Bonds/type=flat joint" --set "Bonds/elements=0")
cairn_bad_input(lab_flat_joint_elements_above "Bonds/elements: must be between 1 and 8, got 9"
  ${_lab} --set "Bonds/type=flat joint" --set "Bonds/elements=9")
cairn_bad_input(lab_flat_joint_slit_fraction "Bonds/slit fraction: must be in [0, 1], got 1.5"
  ${_lab} --set "Bonds/type=flat joint" --set "Bonds/slit fraction=1.5")
# Gapped interfaces: a gapped fraction that is not a probability, a negative initial gap.
cairn_bad_input(lab_flat_joint_gapped_fraction "Bonds/gapped fraction: must be in [0, 1], got -0.1"
  ${_lab} --set "Bonds/type=flat joint" --set "Bonds/gapped fraction=-0.1")
cairn_bad_input(lab_flat_joint_gap_ratio "Bonds/gap ratio: must not be negative" ${_lab}
  --set "Bonds/type=flat joint" --set "Bonds/gap ratio=-0.01")
cairn_bad_input(lab_flat_joint_friction_angle "Bonds/friction angle: must be in [0, 90) degrees"
  ${_lab} --set "Bonds/type=flat joint" --set "Bonds/friction angle=95")
cairn_bad_input(lab_flat_joint_cohesion "Bonds/cohesion mean: must not be negative" ${_lab}
  --set "Bonds/type=flat joint" --set "Bonds/cohesion mean=-1")
# Grains: a negative size, a strength factor that is not positive.
cairn_bad_input(lab_grain_size "Bonds/grain size: must not be negative" ${_lab}
  --set "Bonds/grain size=-1e-3")
cairn_bad_input(lab_grain_strength_factor "Bonds/grain strength factor: must be positive" ${_lab}
  --set "Bonds/type=flat joint" --set "Bonds/grain size=1e-3" --set "Bonds/grain strength factor=0")
# Stress corrosion is a model of the parallel bond and of the flat joint's elements; a contact
# bond has no section to corrode.
cairn_bad_input(lab_contact_bond_corrosion
  "Bonds/corrosion beta1: stress corrosion is implemented for parallel bonds and flat joints"
  ${_lab} --set "Bonds/type=contact" --set "Bonds/corrosion beta1=1e-21")
# Viscous flat joints take their chains' shape from a viscoelastic contact law: refused with
# linear contacts (the lab's and the main job's tunnel's default) and for other bond types.
cairn_bad_input(lab_viscous_joints_linear_contacts
  "Bonds/viscous: needs a viscoelastic contact law" ${_lab}
  --set "Bonds/type=flat joint" --set "Bonds/viscous=true")
cairn_bad_input(lab_viscous_parallel_bonds
  "Bonds/viscous: viscous bonds are implemented for flat joints only" ${_lab}
  --set "Bonds/type=parallel" --set "Contact/model=kelvin" --set "Bonds/viscous=true")
cairn_bad_input(tunnel_viscous_joints_linear_contacts
  "Bonds/viscous: needs a viscoelastic contact law" ${CMAKE_SOURCE_DIR}/cases/tunnel.prm
  --set "Bonds/viscous=true")
cairn_bad_input(lab_stress_tolerance "Specimen/stress tolerance: must be positive" ${_lab}
  --set "Specimen/stress tolerance=0")
cairn_bad_input(lab_save_to_folder "Specimen/save to: cannot create the folder" ${_lab}
  --set "Specimen/save to=${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt/specimen.csv")
# An output folder that cannot be written (below a file; read-only file system; full disk)
# stops before the run with exit code 2 and one line naming --output. The read-only and
# full-disk checks mount small tmpfs folders and run only as root (skipped otherwise, with a
# note in the output).
add_test(NAME bad_input.output_paths
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/check_output_paths.py
          $<TARGET_FILE:cairn> ${CMAKE_SOURCE_DIR}/cases/verification/collision.prm)
# Resuming what cannot be resumed: one line naming --resume, exit code 2.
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
  COMMAND ${CAIRN_EXPECT_ERROR} 2 "/checkpoint): the run stopped before its first checkpoint; start it again without --resume" -- $<TARGET_FILE:cairn>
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
cairn_bad_input(overlap_guard "Time stepping/overlap guard" ${_c}
  --set "Time stepping/overlap guard=0")
# Specimen files with values a hand edit or a corrupt file can get wrong: one line naming the
# ball, exit code 2 (written here at configure time).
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
