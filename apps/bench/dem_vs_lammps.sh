#!/bin/sh
# DEM throughput against LAMMPS on the same dense packings and the same law
# (docs/performance.md, "DEM against LAMMPS"): forcenet's Verlet run on 1 and
# 2 threads against LAMMPS's fastest Hertz configuration, pair_style
# gran/hertz/history with fix wall/gran hertz/history (one coefficient set:
# the contact-weighted mean of the per-pair conversion that dem_bench
# prints), on 1 and 2 MPI ranks. Systems: 2D 2000 disks at rho 0.85 and 3D
# 4000 spheres at rho 0.62, each prepared once by forcenet (dem_bench
# throughput --state) and given to every run, LAMMPS included (--lammps
# writes the same positions, velocities and spins). Every code prints its
# list builds, contacts and kinetic energy after the run, so a reader sees
# the same work was done.
#
# Rates (M particle-steps/s), best of REPEATS runs:
#   1 thread / 1 rank    pinned to one core (taskset -c CORE); forcenet from
#                        its CPU time, LAMMPS from loop time x "% CPU use", so
#                        a shared machine still compares the two fairly;
#   2 threads / 2 ranks  on cores 0 and 1, from wall time: valid on an idle
#                        machine only (the script prints the load average).
# The summary ends with the issue-28 goals and whether each is met:
#   1 core: forcenet >= 3x LAMMPS (2D), >= 2x (3D);
#   2 threads >= 1.7x 1 thread; forcenet 2 threads / LAMMPS 2 ranks >= the
#   same factors as on one core.
# Usage: apps/bench/dem_vs_lammps.sh BUILD_DIR [STEPS_2D] [STEPS_3D] [REPEATS] [CORE]
# (BUILD_DIR configured with -DFORCENET_BUILD_BENCH=ON; needs lmp, and
# mpirun for the 2-rank runs). SKIP_2D=1 or SKIP_3D=1 leave one system out.
set -eu
build=${1:?usage: dem_vs_lammps.sh BUILD_DIR [STEPS_2D] [STEPS_3D] [REPEATS] [CORE]}
steps2=${2:-20000}
steps3=${3:-5000}
repeats=${4:-3}
core=${5:-1}
bench="$build/apps/bench/dem_bench"
[ -x "$bench" ] || { echo "dem_vs_lammps.sh: $bench not found (configure with -DFORCENET_BUILD_BENCH=ON)" >&2; exit 2; }
command -v lmp >/dev/null || { echo "dem_vs_lammps.sh: lmp (LAMMPS) not found" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT INT TERM
mpirun_=$(command -v mpirun || true)
summary="$work/summary"
: >"$summary"

# lammps_rate LOG STEPS cpu|wall: M particle-steps/s of the timed run in LOG
lammps_rate() {
  # the last run of the log is the timed one (the first is the warm-up)
  loop=$(sed -n 's/^Loop time of \([0-9.e+-]*\) on.*/\1/p' "$1" | tail -n1)
  cpu=$(sed -n 's/^\([0-9.]*\)% CPU use.*/\1/p' "$1" | tail -n1)
  natoms=$(sed -n 's/.* for [0-9]* steps with \([0-9]*\) atoms.*/\1/p' "$1" | tail -n1)
  [ "$3" = wall ] && cpu=100
  awk -v l="$loop" -v c="$cpu" -v n="$natoms" -v s="$2" 'BEGIN { printf "%.3f", n * s / (l * c / 100) / 1e6 }'
}
best() { printf '%s\n' "$@" | sort -g | tail -n1; }
rate_of() { sed -n 's/.*: \([0-9.]*\) M particle-steps\/s.*/\1/p'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }'; }
# goal NAME VALUE TARGET: one summary line, "met" or by how much it is missed
goal() {
  awk -v n="$1" -v v="$2" -v t="$3" 'BEGIN {
    if (v >= t) printf "  %-46s %6.2fx  goal >= %.2gx  met\n", n, v, t
    else printf "  %-46s %6.2fx  goal >= %.2gx  MISSED by %.0f %%\n", n, v, t, 100 * (1 - v / t) }' >>"$summary"
}

run_case() {  # preset rho steps factor
  preset=$1 rho=$2 steps=$3 factor=$4
  state="$work/$preset.state"
  # Prepare the dense state once (saved), write the LAMMPS inputs from it.
  out=$(taskset -c "$core" "$bench" throughput --preset "$preset" --rho "$rho" --steps "$steps" --state "$state" \
    --lammps "$work/$preset")
  echo "$out" | sed 's/^/forcenet  /'
  one=$(echo "$out" | rate_of)
  r=1
  while [ "$r" -lt "$repeats" ]; do
    again=$(taskset -c "$core" "$bench" throughput --preset "$preset" --rho "$rho" --steps "$steps" --state "$state" | rate_of)
    one=$(best "$one" "$again")
    r=$((r + 1))
  done
  two=0
  r=0
  while [ "$r" -lt "$repeats" ]; do
    out2=$(taskset -c 0,1 "$bench" throughput --preset "$preset" --rho "$rho" --steps "$steps" --state "$state" --threads 2)
    [ "$r" = 0 ] && echo "$out2" | sed 's/^/forcenet  /'
    two=$(best "$two" "$(echo "$out2" | rate_of)")
    r=$((r + 1))
  done
  echo "forcenet  $preset: best of $repeats: 1 thread $one, 2 threads $two M particle-steps/s"

  rates=""
  r=0
  while [ "$r" -lt "$repeats" ]; do
    (cd "$work" && taskset -c "$core" lmp -in "$work/$preset.hertz.in" -log "$work/$preset.hertz.log" -screen none -nocite)
    rates="$rates $(lammps_rate "$work/$preset.hertz.log" "$steps" cpu)"
    r=$((r + 1))
  done
  lmp1=$(best $rates)
  echo "LAMMPS    $preset gran/hertz/history, 1 rank: $lmp1 M particle-steps/s (runs:$rates);" \
    "after the warm-up $(sed -n 's/^dem_bench after the warm-up: //p' "$work/$preset.hertz.log");" \
    "after the timed run $(sed -n 's/^dem_bench after the run: //p' "$work/$preset.hertz.log"), list builds" \
    "$(sed -n 's/^Neighbor list builds = //p' "$work/$preset.hertz.log" | tail -n1) (timed run)"
  lmp2=0
  if [ -n "$mpirun_" ]; then
    rates=""
    r=0
    while [ "$r" -lt "$repeats" ]; do
      if (cd "$work" && taskset -c 0,1 mpirun --allow-run-as-root --oversubscribe -np 2 \
          lmp -in "$work/$preset.hertz.in" -log "$work/$preset.mpi.log" -screen none -nocite >/dev/null 2>&1); then
        rates="$rates $(lammps_rate "$work/$preset.mpi.log" "$steps" wall)"
      fi
      r=$((r + 1))
    done
    if [ -n "$rates" ]; then
      lmp2=$(best $rates)
      echo "LAMMPS    $preset gran/hertz/history, 2 MPI ranks: $lmp2 M particle-steps/s wall (runs:$rates);" \
        "after the timed run $(sed -n 's/^dem_bench after the run: //p' "$work/$preset.mpi.log")"
    else
      echo "LAMMPS    $preset: the 2-rank runs failed"
    fi
  else
    echo "LAMMPS    $preset: no mpirun, no 2-rank run"
  fi
  {
    echo "$preset ($steps steps; M particle-steps/s): forcenet 1 thread $one, 2 threads $two;" \
      "LAMMPS gran/hertz/history 1 rank $lmp1, 2 ranks $lmp2"
  } >>"$summary"
  goal "$preset: forcenet 1 thread / LAMMPS 1 rank" "$(ratio "$one" "$lmp1")" "$factor"
  goal "$preset: forcenet 2 threads / 1 thread" "$(ratio "$two" "$one")" 1.7
  [ "$lmp2" = 0 ] || goal "$preset: forcenet 2 threads / LAMMPS 2 ranks" "$(ratio "$two" "$lmp2")" "$factor"
}

[ "${SKIP_2D:-0}" = 1 ] || run_case 2d-hertz 0.85 "$steps2" 3
[ "${SKIP_3D:-0}" = 1 ] || run_case 3d-hertz 0.62 "$steps3" 2
echo
echo "Summary ($(date -u '+%Y-%m-%d %H:%M UTC'), load average$(uptime | sed 's/.*load average//'); 1 thread / 1 rank" \
  "pinned to core $core and rated per CPU second, 2 threads / 2 ranks on cores 0,1 and rated per wall second:" \
  "the 2-way figures hold on an idle machine only)"
cat "$summary"
