#!/usr/bin/env bash
# The README's second command (and what CI runs): install what is missing,
# build everything, and run the whole test suite.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

scripts/install-deps.sh
start=$(date +%s)
cmake --preset ci
cmake --build --preset ci
ctest --preset ci --parallel "$(nproc)" --timeout 900
echo "test.sh: build and tests took $(( $(date +%s) - start )) s"
