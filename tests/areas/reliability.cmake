# Reliability: the same bits on repeated runs and any rank count, kill and resume, guards,
# a full disk, hostile input.
# lattice unstable within a few steps; the run must stop with one line naming the step and the
# ball, exit code 1.
add_test(NAME guard.unstable_step
  COMMAND ${CAIRN_EXPECT_ERROR} 1 "moved" -- $<TARGET_FILE:cairn>
          ${CMAKE_SOURCE_DIR}/cases/bench/lattice.prm --set "Time stepping/time step=1e-4"
          --set "Time stepping/allow above critical=true" --set "Lattice/balls=2000"
          --set "Lattice/steps=5000" --output ${CMAKE_CURRENT_BINARY_DIR}/runs/guard_unstable)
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
# SIGTERM to the coupled tunnel, on the failing 18 m zone (three stages, the at-once run below
# one: Tunnel/stages is set for the staged runs only; cracks in every stage): the run stops
# at the next exchange with one line naming the last checkpoint (the end of the previous
# stage), exit 3; resumed: cracks.csv and stages.csv byte-identical, summary.json equal except
# wall time, checkpoint counts and peak memory (a resumed run skips the set-up). SIGKILLs at
# random moments over a whole tunnel run are checkpoint.kill_anywhere_tunnel_* below. On 1 and 2 ranks (a resume on 2 ranks needs the
# kept velocities put back by ball id, not by slot: the restart's rebuild renumbers the balls).
# The far field's own results in summary.json (the elastic reference of the same box,
# elastic_box_convergence_*, and the far-field stress in the band, in_situ_band_stress_*) are
# compared bitwise like everything else: the direct solve is the same on every run and rank
# count (fem/canonical_direct_solver.h).
set(_krt ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/kill_and_resume.py
         --cairn $<TARGET_FILE:cairn> --mpiexec ${MPIEXEC_EXECUTABLE}
         --case ${CMAKE_SOURCE_DIR}/cases/tunnel_seed.prm --files cracks.csv,stages.csv
         --ignore peak_memory_bytes --ignore bytes_per_ball
         --set "Tunnel/zone radius=18" --set "Tunnel/sigma_c=26.6e6"
         --set "Bonds/tensile strength mean=12e6" --set "Bonds/shear strength mean=12e6"
         --set "Specimen/floaters=remove")
add_test(NAME checkpoint.tunnel_sigterm_1rank
  COMMAND ${_krt} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_sigterm_1rank --seed 10
          --signal TERM --set "Tunnel/stages=3")
add_test(NAME checkpoint.tunnel_sigterm_2ranks
  COMMAND ${_krt} --np 2 --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_sigterm_2ranks
          --seed 10 --signal TERM --set "Tunnel/stages=3")
set_tests_properties(checkpoint.tunnel_sigterm_1rank checkpoint.tunnel_sigterm_2ranks PROPERTIES
  ENVIRONMENT "${CAIRN_MPI_ENV}" TIMEOUT 900
  PASS_REGULAR_EXPRESSION "bitwise identical: True" FAIL_REGULAR_EXPRESSION "FAIL")
set_tests_properties(checkpoint.tunnel_sigterm_2ranks PROPERTIES PROCESSORS 2)
# The same with the release all at once (Tunnel/release = at once: one stage of 2000 dynamic
# steps and the relaxation with coarse corrections, most of the run): the SIGTERM lands inside
# the stage (measured: at step 21 775, 18 475 steps into the stage's 40 380, in its
# relaxation; the stage's step count tells a resumed run whether it is still in the dynamic
# phase, a kill inside the first 2000 steps is not what this seed draws). 1 rank, 198 s.
add_test(NAME checkpoint.tunnel_at_once_sigterm_1rank
  COMMAND ${_krt} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_at_once_sigterm_1rank
          --seed 10 --signal TERM --set "Tunnel/release=at once")
set_tests_properties(checkpoint.tunnel_at_once_sigterm_1rank PROPERTIES
  ENVIRONMENT "${CAIRN_MPI_ENV}" TIMEOUT 900
  PASS_REGULAR_EXPRESSION "bitwise identical: True" FAIL_REGULAR_EXPRESSION "FAIL")
# The small failing tunnel of tests/areas/tunnel.cmake (tunnel_small_*: 18 m zone, ~150
# cracks): 2 ranks twice, and 1 rank against 2 ranks, give summary.json files equal in every
# number (the far field's elastic_box_convergence_* and in_situ_band_stress_* included) but
# the wall time and the memory. 1 against 2 ranks also leaves out the rank count and the
# checkpoint's size (one block per rank). Tolerance: none (bitwise): the particles are
# rank-independent (dem/forces.h), the far field's direct solve sums every contribution in a
# rank-independent order and factorizes on one rank, and the tie forces' totals
# in_situ_tie_force_* are summed in ball-id order (OverlapCoupling::tie_forces).
set(_same_summary ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/compare_summaries.py)
add_test(NAME reproducibility.tunnel_2ranks_twice_summary
  COMMAND ${_same_summary} ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_2ranks/summary.json
          ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_2ranks_repeat/summary.json
          --all -wall_s -peak_memory_bytes -bytes_per_ball)
set_tests_properties(reproducibility.tunnel_2ranks_twice_summary PROPERTIES
  FIXTURES_REQUIRED "tunnel_small_2ranks;tunnel_small_2ranks_repeat")
add_test(NAME reproducibility.tunnel_1_vs_2_ranks_summary
  COMMAND ${_same_summary} ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_1rank/summary.json
          ${CMAKE_CURRENT_BINARY_DIR}/runs/tunnel_small_2ranks/summary.json
          --all -wall_s -peak_memory_bytes -bytes_per_ball -ranks -checkpoint_bytes)
set_tests_properties(reproducibility.tunnel_1_vs_2_ranks_summary PROPERTIES
  FIXTURES_REQUIRED "tunnel_small_1rank;tunnel_small_2ranks")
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
# Guards (the NaN-force, large-move and overlap guards are also unit tests, test_checkpoint.cc).
# Overlap: two balls meeting at 50 m/s with k_n = 1e7 N/m would overlap by
# v sqrt(m*/k) = 0.10 m = 1.0 R; the run stops when the overlap passes 0.5 R, naming both balls.
add_test(NAME guard.overlap
  COMMAND ${CAIRN_EXPECT_ERROR} 1 "balls 0 and 1 overlap by" -- $<TARGET_FILE:cairn>
          ${_c} --set "Collision/approach speed=50"
          --output ${CMAKE_CURRENT_BINARY_DIR}/runs/guard_overlap)
# A guard mid-run (the overlap guard set to 0.01 R fires at step 10664 of the lab test) leaves
# the last checkpoint (step 10000), a complete history.csv and summary.json (status failed);
# resumed, the run stops at the same step with the same message.
add_test(NAME guard.keeps_checkpoint_and_output
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/guard_keeps_checkpoint.py
          $<TARGET_FILE:cairn> ${_lab} ${CMAKE_CURRENT_BINARY_DIR}/runs/guard_keeps_checkpoint
          "Specimen/load from=${_spec}" "Time stepping/overlap guard=0.01")
set_tests_properties(guard.keeps_checkpoint_and_output PROPERTIES FIXTURES_REQUIRED lab_specimen)
# The far-field guard: a linear solve that does not converge stops the run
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
          $<TARGET_FILE:cairn> ${CMAKE_SOURCE_DIR}/cases/tunnel_seed.prm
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
# Kill anywhere: the case run uninterrupted (its checkpoints watched: the timeline of the
# kills), then again interrupted at several random moments on that run's checkpoint sequence
# (every part of the run gets one: the genesis, the lab's seating, the tunnel's installation
# and coupled in-situ relaxation, the loading or the stages; one of them a SIGTERM, the others
# SIGKILL), resumed after each (afresh while no checkpoint exists yet; the phase of the
# checkpoint each resume starts from is printed), and completed: balls.csv, cracks.csv and the
# CSV histories byte-identical, summary.json equal except wall time and checkpoint counts. A
# part of the run that no resume started from is a FAIL.
# Tolerance: none (bitwise). The seed of the moments is printed; replay a failure with
#   tests/regression/kill_anywhere.py --seed S ... (the same arguments).
# The lab: the small specimen of lab_specimen (406 balls), made by its genesis in every run
# (about 22 s of its 25 s on 1 rank), checkpoints every 2000 steps.
set(_ka ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/kill_anywhere.py
        --cairn $<TARGET_FILE:cairn> --mpiexec ${MPIEXEC_EXECUTABLE}
        --case ${CMAKE_SOURCE_DIR}/cases/lab/uniaxial.prm
        --set "Specimen/width=0.01" --set "Specimen/height=0.02")
add_test(NAME checkpoint.kill_anywhere_lab_1rank
  COMMAND ${_ka} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/kill_anywhere_lab_1rank --seed 1)
add_test(NAME checkpoint.kill_anywhere_lab_2ranks
  COMMAND ${_ka} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/kill_anywhere_lab_2ranks --seed 2
          --np 2)
# The genesis reproducer of lab_genesis_at_rest, whose servo fails and whose settling (the
# relaxations at rest and the quasi-static unloading) takes over: six interruptions reach
# the settling's safe points too.
add_test(NAME checkpoint.kill_anywhere_lab_settle_1rank
  COMMAND ${_ka} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/kill_anywhere_lab_settle_1rank
          --seed 5 --kills 6 --set "Specimen/seed=3" --set "Bonds/seed=13"
          --set "Specimen/floaters=remove" --set "Bonds/stiffness ratio=1.0"
          --set "Contact/shear stiffness=6.2e10")
# A SIGTERM at a random moment inside the genesis: a checkpoint whose header's phase is
# "genesis", exit code 3, status interrupted; resumed, bitwise identical.
add_test(NAME checkpoint.sigterm_in_genesis_1rank
  COMMAND ${_ka} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/sigterm_in_genesis_1rank --seed 3
          --term-in-genesis)
# The same specimen tiled from a periodic 5 mm cell (51 balls; 363 balls cut out): its rough
# faces are seated by the servo platens and side walls, the full 100 000 steps here (phase
# "seating", friction 0 until it ends); interrupted in the genesis, the seating and the loading.
add_test(NAME checkpoint.kill_anywhere_lab_seating_1rank
  COMMAND ${_ka} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/kill_anywhere_lab_seating_1rank
          --seed 4 --kills 5 --set "Specimen/genesis=periodic" --set "Specimen/cell size=0.005")
set_tests_properties(checkpoint.kill_anywhere_lab_1rank checkpoint.kill_anywhere_lab_2ranks
                     checkpoint.kill_anywhere_lab_settle_1rank checkpoint.sigterm_in_genesis_1rank
                     checkpoint.kill_anywhere_lab_seating_1rank
  PROPERTIES ENVIRONMENT "${CAIRN_MPI_ENV}" TIMEOUT 900 LABELS reliability
  PASS_REGULAR_EXPRESSION "bitwise identical: True" FAIL_REGULAR_EXPRESSION "FAIL")
set_tests_properties(checkpoint.kill_anywhere_lab_2ranks PROPERTIES PROCESSORS 2)
# The tunnel: the smallest coupled case with every phase, a 3 m tunnel in a zone r < 7 m
# (band to 9 m, far field 40 m wide), a 4 m cell (103 balls, 73 000 steps) made by its genesis
# and tiled (1 817 balls; the genesis is about 1.3 s of a 6.5 s run on 1 rank, a third of the
# run on 2), the installation (4 iterations) and the coupled in-situ relaxation (safe points at
# their exchanges: checkpoints of the phase "in-situ"), two stages of 2 000 steps; the weaker
# rock of tunnel_small_* (9 cracks). Checkpoints every 300 steps (the set-up has about 3 600);
# interrupted 8 times on 1 rank, 6 on 2: every resume from the genesis, the installation, the
# coupled relaxation and the stages at least once. cracks.csv, stages.csv,
# installation.csv byte-identical, summary.json key by key (the far field's numbers included)
# but for wall time, memory and the checkpoints' count and size.
set(_kat ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/kill_anywhere.py
         --cairn $<TARGET_FILE:cairn> --mpiexec ${MPIEXEC_EXECUTABLE}
         --case ${CMAKE_SOURCE_DIR}/cases/tunnel_seed.prm --interval-steps 300
         --files cracks.csv,stages.csv,installation.csv
         --ignore peak_memory_bytes --ignore bytes_per_ball
         --set "Tunnel/radius=3" --set "Tunnel/zone radius=7" --set "Tunnel/band width=2"
         --set "Tunnel/far field width=40" --set "Specimen/cell size=4" --set "Tunnel/stages=2"
         --set "Bonds/tensile strength mean=12e6" --set "Bonds/shear strength mean=12e6"
         --set "Tunnel/sigma_c=26.6e6" --set "Specimen/floaters=remove")
add_test(NAME checkpoint.kill_anywhere_tunnel_1rank
  COMMAND ${_kat} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/kill_anywhere_tunnel_1rank --seed 1
          --kills 8)
add_test(NAME checkpoint.kill_anywhere_tunnel_2ranks
  COMMAND ${_kat} --workdir ${CMAKE_CURRENT_BINARY_DIR}/runs/kill_anywhere_tunnel_2ranks --seed 2
          --kills 6 --np 2)
set_tests_properties(checkpoint.kill_anywhere_tunnel_1rank checkpoint.kill_anywhere_tunnel_2ranks
  PROPERTIES ENVIRONMENT "${CAIRN_MPI_ENV}" TIMEOUT 600 LABELS reliability
  PASS_REGULAR_EXPRESSION "bitwise identical: True" FAIL_REGULAR_EXPRESSION "FAIL")
set_tests_properties(checkpoint.kill_anywhere_tunnel_2ranks PROPERTIES PROCESSORS 2)
