# The coupled tunnel in the seed material (cases/tunnel_seed.prm) with bond failure: the
# pre-analysis zone, 1 and 2 ranks, the depth of failure read independently, an unsettled stage.
# At sigma_max/sigma_c = 1.62 the in-situ sigma1 - sigma3 (13.2 MPa) is within 3 % of the
# crack-initiation level (sigma_c/3 = 13.6 MPa): the Kirsch field exceeds it out to where the
# pre-analysis stops (6 a), and the run says the zone is that wide only because of it (the
# 100 m far field then stops the run at once). At sigma_max/sigma_c = 1 (zone to 26.15 m) it must
# not say so.
add_test(NAME tunnel_zone.capped_warning
  COMMAND $<TARGET_FILE:cairn> ${_tunnel_prm} --set "Tunnel/sigma_max over sigma_c=1.62"
          --set "Tunnel/far field width=100"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_zone_capped)
set_tests_properties(tunnel_zone.capped_warning PROPERTIES
  PASS_REGULAR_EXPRESSION "particle zone r < 80[.0]* m.*warning: the elastic sigma1 - sigma3 exceeds the crack-initiation level.*out to 6 a")
add_test(NAME tunnel_zone.no_warning_below
  COMMAND $<TARGET_FILE:cairn> ${_tunnel_prm} --set "Tunnel/far field width=58"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_zone_below)
set_tests_properties(tunnel_zone.no_warning_below PROPERTIES
  PASS_REGULAR_EXPRESSION "particle zone r < 26.15[0]* m"
  FAIL_REGULAR_EXPRESSION "where the pre-analysis stops")
# The coupled tunnel with bond failure on 1 and 2 ranks: a small zone
# (r < 18 m), two stages, a weaker rock (bond strengths 12 MPa instead of 30, so that the wall
# fails at sigma_max/sigma_c = 1 of the seed material: ~150 cracks, r_f/a ~ 1.2). The DEM is
# the same on any rank count to the last bit (fixed-point Love-Weber sums; the far field's
# displacements handed to the balls rounded to 1e-10 m, coupling/README.md), so 1 rank, 2 ranks
# and 2 ranks again give byte-identical cracks.csv; the bounds (crack count within 2 %,
# r_f/a within 0.05 a) follow and are checked as well. The in-situ stress is pinned at
# sigma1/sigma3 = 10.64/5.32 MPa (Tunnel/sigma_c = 26.6 MPa, the UCS of a rough-ended
# specimen), and the cell's floaters are removed: the tests need a failing case, not a
# calibrated one.
set(_tun SET "Tunnel/zone radius=18" "Tunnel/stages=2" "Bonds/tensile strength mean=12e6"
             "Bonds/shear strength mean=12e6" "Tunnel/sigma_c=26.6e6" "Specimen/floaters=remove")
cairn_case(tunnel_small_1rank tunnel_seed.prm ${_tun})
cairn_case(tunnel_small_2ranks tunnel_seed.prm NP 2 ${_tun})
cairn_case(tunnel_small_2ranks_repeat tunnel_seed.prm NP 2 ${_tun})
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
# of the definition in docs/tunnel.md (tests/regression/depth_of_failure.py: the same windows, threshold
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
  COMMAND $<TARGET_FILE:cairn> ${CMAKE_SOURCE_DIR}/cases/tunnel_seed.prm ${_tun_sets}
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
cairn_case(tunnel_stage_limit tunnel_seed.prm ${_tun} "Tunnel/maximum stage steps=4000"
  CHECK "excavation_converged == False" "stages_not_converged >= 1")
# The sweep report's ensemble statistics (mean and 95 % confidence half-width over packings,
# Student's t, Martin's band) against printed t tables and values worked by hand, and the
# report on a synthetic sweep (tests/regression/sweep_statistics.py states each tolerance).
add_test(NAME tunnel_sweep.ensemble_statistics
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/sweep_statistics.py)
set_tests_properties(tunnel_sweep.ensemble_statistics PROPERTIES
  PASS_REGULAR_EXPRESSION "all checks passed")
# The tunnel in the flat-jointed granite (cases/tunnel.prm, the main job's material, docs/tunnel.md) on a small
# zone (r < 18 m) in two stages at sigma_max/sigma_c = 1, 2 ranks. Independent checks:
# - the flat joints are what was installed (bond_type);
# - no crack at the in-situ state: sigma1 - sigma3 = 0.2 sigma_c there, below the granite's lab
#   crack initiation (0.44 UCS, docs/lab_calibration.md);
# - the side wall, where Kirsch's wall hoop stress is 3 sigma3 - sigma1 = 0.2 sigma_c (no
#   cracking), carries Kirsch's sigma_theta within 10 %, the coupling's bound of coupling_kirsch;
# - the wall's cracks lie where Kirsch's hoop stress is highest: at least 5 within 1.5 a and
#   at least half of them in the +-30 degree sectors about the crown and the invert (a third of
#   the wall), where sigma_theta is 0.8-1.0 sigma_max, against at most 0.4 sigma_max (below
#   crack initiation) about the side walls. A uniform spread would put a third there; the bound
#   is halfway between that and Kirsch's all, because the grains scatter the contact forces
#   about the mean stress (tests/regression/cracks_where_kirsch.py; measured 34 of 40 here, 30
#   of 35 with three stages, 21 of 23 on the pre-analysis zone, and 14 of 23 with a 4 m
#   periodic cell, whose repeated packing gives repeated weak spots).
# Cost: 40 s of CPU per rank, 154 s wall through ctest with the machine's other jobs beside it
# (load about 6 on 2 cores; ranks spin while they wait, so an upper bound; the 8 m cell's
# genesis, 12 900 steps of 8 423 balls); the pre-analysis zone's run (16 004 balls) takes 14 s
# of CPU per rank at load 2.
cairn_case(tunnel_granite_small tunnel.prm NP 2
  SET "Tunnel/zone radius=18" "Tunnel/stages=2"
  CHECK "bond_type == 'flat joint'" "in_situ_cracks == 0"
        "abs(sigma_theta_sidewall_MPa / kirsch_sigma_theta_sidewall_MPa - 1) < 0.10")
add_test(NAME tunnel_granite_small.cracks_where_kirsch
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/cracks_where_kirsch.py
          ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_granite_small --min-cracks 5 --min-fraction 0.5)
set_tests_properties(tunnel_granite_small.cracks_where_kirsch PROPERTIES
  FIXTURES_REQUIRED tunnel_granite_small PASS_REGULAR_EXPRESSION "all checks passed")
# cases/bench/tunnel_stress_path.py reads a known uniform stress from a synthetic staged run (a
# triangular lattice of bonded balls whose bond forces are solved from the stress by the
# lattice cell's Love-Weber form; tests/regression/tunnel_stress_path_lattice.py): the rows'
# sigma_r, sigma_theta to 1e-9, the supports scaled by 1 - relaxation, the crack's stage.
add_test(NAME tunnel_stress_path.uniform_lattice
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/tunnel_stress_path_lattice.py)
set_tests_properties(tunnel_stress_path.uniform_lattice PROPERTIES
  PASS_REGULAR_EXPRESSION "all checks passed")
