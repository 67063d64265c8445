#!/usr/bin/env bash
# scripts/long-runs.sh's `bank` step: a realization that is done goes into the
# bank with its small files, nothing is copied again while they stay the same,
# and the realization is copied again when any of them changes (a later
# `compress-demo --resume --refine-only` adds refine.csv and a cpu.txt line to
# a realization the DEM stopped, and leaves its measures.json as it was).
#   long_runs_bank.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
work=$(cd "$work" && pwd)
runs=$(realpath --relative-to="$src" "$work/runs")  # the script takes --runs relative to the repository
bank=$work/bank
run=$work/runs/ens-x/run-01
to=$bank/ens-x/run-01
mkdir -p "$run"
printf 'preset = 3d-hertz\n' > "$work/runs/ens-x/ensemble.txt"
printf 'state = failed: stage 23 (rho -> 0.750000): a test stop\n' > "$run/progress.txt"
printf '{}\n' > "$run/measures.json"
printf 'stage\n0\n' > "$run/stages.csv"
printf '# the record\n10.00 11.00 failed\n' > "$run/cpu.txt"
printf 'cpu = a test\ncores = 2\n' > "$run/machine.txt"
printf 'not banked\n' > "$run/checkpoint.bin"
fake=$work/compress-demo  # the bank step runs no DEM
printf '#!/bin/sh\nexit 0\n' > "$fake"
chmod +x "$fake"

fail() { echo "long_runs_bank: $*" >&2; exit 1; }
bank_step() {
  out=$("$src/scripts/long-runs.sh" "$fake" --runs "$runs" --bank "$bank" --bank-every 0 bank 2>&1) ||
    fail "the bank step failed: $out"
  grep -q "bank: $1 new or changed" <<<"$out" || fail "expected $1 new or changed, got: $out"
}

bank_step 1
for f in progress.txt measures.json stages.csv cpu.txt machine.txt; do
  cmp -s "$run/$f" "$to/$f" || fail "$f was not banked"
done
[ ! -e "$to/checkpoint.bin" ] || fail "the checkpoint was banked"
[ ! -e "$to/refine.csv" ] || fail "a refine.csv appeared"

bank_step 0

# The refinement, run later from the checkpoint.
printf 'sub_stage\n1\n' > "$run/refine.csv"
printf '20.00 21.00 refined\n' >> "$run/cpu.txt"
bank_step 1
cmp -s "$run/refine.csv" "$to/refine.csv" || fail "refine.csv was not banked"
cmp -s "$run/cpu.txt" "$to/cpu.txt" || fail "cpu.txt's new line was not banked"
bank_step 0
rm -rf "$work"
echo "long_runs_bank: ok"
