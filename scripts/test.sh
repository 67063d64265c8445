#!/usr/bin/env bash
# The README's second command (and what CI runs, .ci/run): install what is
# missing, then five stages (docs/reliability.md, "What CI runs"):
#   1. the optimised build (the same build/release tree scripts/demo.sh made,
#      now with the tests) and every test but the `long` ones; configured with
#      FORCENET_REQUIRE_TEST_DEPS=ON, so a missing test tool (MPI, lmp,
#      python3-gudhi, python3-vtk9, gnuplot, the Python test packages) stops
#      it at once instead of leaving tests out;
#   1b. the `long` tests in the same tree (the soak, the 10^6-sized stress
#      cases, the long DEM energy test, the Python package's pip install);
#   2. every target again under AddressSanitizer + UBSan, the DEM included,
#      and every test but the `long` ones;
#   3. ThreadSanitizer over the parallel paths (scripts/tsan.sh);
#   4. the libFuzzer harnesses, built with clang, 10^4 executions each
#      (scripts/fuzz.sh).
# FORCENET_SKIP_LONG=1, FORCENET_SKIP_ASAN=1, FORCENET_SKIP_TSAN=1,
# FORCENET_SKIP_FUZZ=1 leave out stage 1b, 2, 3 or 4 for a quick local run.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

scripts/install-deps.sh
jobs=$(nproc)
begin=$(date +%s)
stage() {  # stage N TEXT START: one line with the stage's wall time
  echo "test.sh: stage $1 ($2) took $(( $(date +%s) - $3 )) s"
}

# Stage 1. demo.sh configures this tree without tests (and so without their
# packages); switching them on keeps every object it built.
start=$(date +%s)
# Without mpicxx, FORCENET_WITH_MPI=OFF and FORCENET_REQUIRE_TEST_DEPS make
# the configure step fail, naming MPI and its packages.
mpi=OFF
command -v mpicxx >/dev/null 2>&1 && mpi=ON
# The benchmark programs are built too (not run: benchmarks are not tests), so
# that apps/bench/*.sh keep compiling against the library.
cmake --preset release -DFORCENET_BUILD_TESTS=ON -DFORCENET_BUILD_BENCH=ON -DFORCENET_WITH_MPI=$mpi -DFORCENET_REQUIRE_TEST_DEPS=ON
cmake --build --preset release
ctest --preset release --label-exclude long --parallel "$jobs" --timeout 900
stage 1 "optimised build and tests" "$start"

if [[ "${FORCENET_SKIP_LONG:-0}" != 1 ]]; then
  start=$(date +%s)
  ctest --preset release --label-regex long --parallel "$jobs" --timeout 1800
  stage 1b "the long tests" "$start"
fi

if [[ "${FORCENET_SKIP_ASAN:-0}" != 1 ]]; then
  start=$(date +%s)
  cmake --preset asan
  cmake --build --preset asan
  ctest --preset asan --parallel "$jobs" --timeout 1800
  stage 2 "ASan + UBSan build and tests" "$start"
fi

if [[ "${FORCENET_SKIP_TSAN:-0}" != 1 ]]; then
  start=$(date +%s)
  scripts/tsan.sh
  stage 3 "ThreadSanitizer over the parallel paths" "$start"
fi

if [[ "${FORCENET_SKIP_FUZZ:-0}" != 1 ]]; then
  start=$(date +%s)
  scripts/fuzz.sh all 10000
  stage 4 "fuzz harnesses, clang, 10^4 runs each" "$start"
fi
echo "test.sh: all stages took $(( $(date +%s) - begin )) s; CPU time (user, system) of this shell, then of its children:"
times
