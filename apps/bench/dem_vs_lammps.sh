#!/bin/sh
# DEM throughput against LAMMPS GRANULAR on the same dense packings, one core
# each (taskset -c 1), rates from CPU time (the machines are shared).
# Usage: apps/bench/dem_vs_lammps.sh BUILD_DIR [STEPS_2D] [STEPS_3D]
# (BUILD_DIR configured with -DFORCENET_BUILD_BENCH=ON; needs `lmp` on PATH).
set -eu
build=${1:?usage: dem_vs_lammps.sh BUILD_DIR [STEPS_2D] [STEPS_3D]}
steps2=${2:-20000}
steps3=${3:-5000}
bench="$build/apps/bench/dem_bench"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run_case() {  # preset rho steps
  out=$(taskset -c 1 "$bench" throughput --preset "$1" --rho "$2" --steps "$3" --lammps "$work/$1")
  echo "forcenet  $out"
  ours=$(echo "$out" | sed -n 's/.*: \([0-9.]*\) M particle-steps\/s.*/\1/p')
  (cd "$work" && taskset -c 1 lmp -in "$work/$1.in" -log "$work/$1.log" -screen none)
  loop=$(sed -n 's/^Loop time of \([0-9.e+-]*\) on.*/\1/p' "$work/$1.log")
  cpu=$(sed -n 's/^\([0-9.]*\)% CPU use.*/\1/p' "$work/$1.log")
  natoms=$(sed -n 's/.* for [0-9]* steps with \([0-9]*\) atoms.*/\1/p' "$work/$1.log")
  lammps=$(awk -v l="$loop" -v c="$cpu" -v n="$natoms" -v s="$3" 'BEGIN { printf "%.3f", n * s / (l * c / 100) / 1e6 }')
  echo "LAMMPS    $1: $natoms atoms kept of the packing, loop $loop s wall at $cpu % CPU: $lammps M particle-steps/s"
  awk -v a="$ours" -v b="$lammps" -v p="$1" 'BEGIN { printf "ratio     %s: forcenet / LAMMPS = %.2f\n", p, a / b }'
}

[ "${SKIP_2D:-0}" = 1 ] || run_case 2d-hertz 0.85 "$steps2"
run_case 3d-hertz 0.62 "$steps3"
