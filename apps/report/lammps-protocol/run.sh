#!/bin/sh
# One realization of the paper's protocol in LAMMPS (README.md here):
#   lammps-protocol setup   forcenet's start of the seed and the converted law
#   lmp -in in.protocol     the stages, one dump of the network per stage
#   lammps-protocol measure the dumps read by forcenet -> stages.csv
# Usage: run.sh BUILD_DIR RUN_DIR SEED [setup options, e.g. --size paper]
# (LMP=... names another LAMMPS binary, LAMMPS_PROTOCOL_TOOL=... another tool)
# RUN_DIR gets start.data, params.in, setup.txt, lammps.log, stages.txt,
# dumps/ and stages.csv. Exit status: lmp's or lammps-protocol's (2: bad input).
set -eu
build=${1:?usage: run.sh BUILD_DIR RUN_DIR SEED [setup options]}
run=${2:?usage: run.sh BUILD_DIR RUN_DIR SEED [setup options]}
seed=${3:?usage: run.sh BUILD_DIR RUN_DIR SEED [setup options]}
shift 3
here=$(cd "$(dirname "$0")" && pwd)
tool=${LAMMPS_PROTOCOL_TOOL:-"$build/apps/report/lammps-protocol"}
lmp=${LMP:-lmp}
[ -x "$tool" ] || { echo "run.sh: $tool not found (build the target lammps-protocol)" >&2; exit 2; }
command -v "$lmp" >/dev/null 2>&1 || { echo "run.sh: LAMMPS ($lmp) not found (Debian package lammps)" >&2; exit 2; }
mkdir -p "$run"
rm -rf "$run/dumps" "$run/stages.txt" "$run/stages.csv"
"$tool" setup --seed "$seed" "$@" -o "$run"
start=$(date +%s)
if ! (cd "$run" && "$lmp" -in "$here/in.protocol" -log lammps.log -screen none -nocite >/dev/null); then
  echo "run.sh: LAMMPS failed; the end of $run/lammps.log:" >&2
  tail -n 5 "$run/lammps.log" >&2
  exit 1
fi
end=$(date +%s)
"$tool" measure "$run"
echo "lammps_seconds = $((end - start))" >> "$run/setup.txt"
lmp_version=$(sed -n 's/^LAMMPS (\(.*\))$/\1/p' "$run/lammps.log" | head -n1)
echo "lammps_version = $lmp_version" >> "$run/setup.txt"
