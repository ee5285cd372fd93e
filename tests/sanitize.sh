#!/bin/sh
# tests/sanitize.sh [BUILD_DIR] [ctest arguments...]: builds cairn with AddressSanitizer and
# UndefinedBehaviorSanitizer (-DCAIRN_SANITIZE=ON) and runs the whole ctest suite
# under them. Default BUILD_DIR: build-asan next to this tests/ folder.
# Environment: JOBS (build parallelism, default 1), CTEST_JOBS (default 1).
#
# Build type: Release with -g, i.e. RelWithDebInfo in effect. CMAKE_BUILD_TYPE=RelWithDebInfo
# itself is refused by DEAL_II_SETUP_TARGET ("neither Debug nor Release"), and Debug would link
# the debug deal.II and make the suite an order of magnitude slower.
#
# Sanitizer options:
# - ASan: detect_leaks=0, because OpenMPI (and PETSc through deal.II) leak by design at
#   MPI_Finalize; tests/asan.supp lists what LeakSanitizer would report if you switch it on
#   (CAIRN_DETECT_LEAKS=1). halt_on_error / abort_on_error: stop at the first report, with a
#   nonzero exit, so ctest fails and the fuzzer classifies it as a crash.
# - UBSan: halt_on_error=1, print_stacktrace=1: any undefined behaviour fails the test.
# - OpenMPI as root, oversubscribed: the ctest environment already sets what mpirun needs.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=$(dirname "$here")
build=${1:-$src/build-asan}
[ $# -gt 0 ] && shift
jobs=${JOBS:-1}
ctest_jobs=${CTEST_JOBS:-1}

leaks=${CAIRN_DETECT_LEAKS:-0}
ASAN_OPTIONS="detect_leaks=$leaks:halt_on_error=1:abort_on_error=1:detect_stack_use_after_return=0:strict_string_checks=1:check_initialization_order=1"
UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
LSAN_OPTIONS="suppressions=$here/asan.supp:print_suppressions=0"
export ASAN_OPTIONS UBSAN_OPTIONS LSAN_OPTIONS

start=$(date +%s)
cmake -S "$src" -B "$build" -DCAIRN_SANITIZE=ON -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_FLAGS="-g"
cmake --build "$build" -j "$jobs"
built=$(date +%s)
status=0
ctest --test-dir "$build" --output-on-failure -j "$ctest_jobs" --timeout 1500 "$@" || status=$?
end=$(date +%s)
echo "sanitize.sh: build $((built - start)) s, ctest $((end - built)) s, total $((end - start)) s;" \
     "ctest exit $status"
exit $status
