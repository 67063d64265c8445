#!/bin/sh
# Seeds FIRST..LAST of the LAMMPS protocol, one at a time (run.sh each), and
# their small tables copied for the report: DATA/seed-NN/{stages.csv,setup.txt}.
# Usage: ensemble.sh BUILD_DIR RUNS_DIR DATA_DIR FIRST LAST [--resume] [setup options]
# (--resume: run.sh --resume for each seed; finished seeds are only copied)
# e.g.   nice -n 10 taskset -c 1 apps/report/lammps-protocol/ensemble.sh build/release \
#          runs/lammps-protocol/small docs/data/lammps-protocol/small 1 5
set -eu
build=${1:?usage: ensemble.sh BUILD_DIR RUNS_DIR DATA_DIR FIRST LAST [setup options]}
runs=${2:?usage: ensemble.sh BUILD_DIR RUNS_DIR DATA_DIR FIRST LAST [setup options]}
data=${3:?usage: ensemble.sh BUILD_DIR RUNS_DIR DATA_DIR FIRST LAST [setup options]}
first=${4:?usage: ensemble.sh BUILD_DIR RUNS_DIR DATA_DIR FIRST LAST [setup options]}
last=${5:?usage: ensemble.sh BUILD_DIR RUNS_DIR DATA_DIR FIRST LAST [setup options]}
shift 5
here=$(cd "$(dirname "$0")" && pwd)
seed=$first
while [ "$seed" -le "$last" ]; do
  name=$(printf 'seed-%02d' "$seed")
  "$here/run.sh" "$build" "$runs/$name" "$seed" "$@"
  mkdir -p "$data/$name"
  cp "$runs/$name/stages.csv" "$runs/$name/setup.txt" "$data/$name/"
  seed=$((seed + 1))
done
