#!/usr/bin/env bash
# The README's second command (and what CI runs): install what is missing,
# build everything and run the test suite, then build again with ASan + UBSan
# and run the unit tests under them (docs/reliability.md).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

scripts/install-deps.sh

# Stage 1: the optimised build and every test but the `long` ones
# (ctest --test-dir build/ci -L long runs those).
start=$(date +%s)
cmake --preset ci
cmake --build --preset ci
ctest --preset ci --parallel "$(nproc)" --timeout 900
echo "test.sh: stage 1 (build and tests) took $(( $(date +%s) - start )) s"

# Stage 2: the unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer.
# The asan test preset leaves out the long, lammps, oracle and install tests
# (real LAMMPS runs, python oracles, a second build), which stage 1 ran.
# FORCENET_SKIP_ASAN=1 skips this stage for a quick local run.
if [[ "${FORCENET_SKIP_ASAN:-0}" != 1 ]]; then
  start=$(date +%s)
  cmake --preset asan
  cmake --build --preset asan
  ctest --preset asan --parallel "$(nproc)" --timeout 900
  echo "test.sh: stage 2 (ASan + UBSan build and unit tests) took $(( $(date +%s) - start )) s"
fi
