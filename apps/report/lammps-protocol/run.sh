#!/bin/sh
# One realization of the paper's protocol in LAMMPS (README.md here):
#   lammps-protocol setup   forcenet's start of the seed and the converted law
#   lmp -in in.protocol     the stages, one dump of the network per stage
#   lammps-protocol measure the dumps read by forcenet -> stages.csv
# Usage: run.sh BUILD_DIR RUN_DIR SEED [--resume] [setup options, e.g. --size paper]
# (LMP=... names another LAMMPS binary, LAMMPS_PROTOCOL_TOOL=... another tool;
# LAMMPS_PROTOCOL_HALT_STEP=N stops LAMMPS with an error at step N, a test's
# stand-in for a kill)
# RUN_DIR gets start.data, params.in, setup.txt, in.protocol (the copy the run
# uses), lammps.log, stages.txt, dumps/, the latest restart point
# (resume.in + restart.STEP.bin), timing.txt and, at the end, stages.csv.
# --resume continues RUN_DIR from its restart point (from the start if it has
# no run or no restart point yet); it refuses (exit 2) if RUN_DIR's setup.txt differs from the one
# the setup options give or the commands of its in.protocol from this
# directory's.
# Exit status: lmp's or lammps-protocol's (2: bad input).
set -eu
usage="usage: run.sh BUILD_DIR RUN_DIR SEED [--resume] [setup options]"
build=${1:?$usage}
run=${2:?$usage}
seed=${3:?$usage}
shift 3
resume=0
n=$#
while [ "$n" -gt 0 ]; do
  a=$1
  shift
  if [ "$a" = "--resume" ]; then resume=1; else set -- "$@" "$a"; fi
  n=$((n - 1))
done
here=$(cd "$(dirname "$0")" && pwd)
tool=${LAMMPS_PROTOCOL_TOOL:-"$build/apps/report/lammps-protocol"}
lmp=${LMP:-lmp}
[ -x "$tool" ] || { echo "run.sh: $tool not found (build the target lammps-protocol)" >&2; exit 2; }
command -v "$lmp" >/dev/null 2>&1 || { echo "run.sh: LAMMPS ($lmp) not found (Debian package lammps)" >&2; exit 2; }
halt=""
[ -n "${LAMMPS_PROTOCOL_HALT_STEP:-}" ] && halt="-var halt_step $LAMMPS_PROTOCOL_HALT_STEP"

kept=0
segments=1
lmp_args=""
log=lammps.log
if [ "$resume" = 1 ] && [ ! -f "$run/setup.txt" ]; then
  echo "run.sh: $run has no run yet; starting it from the beginning" >&2
  resume=0
fi
if [ "$resume" = 1 ]; then
  if grep -q '^lammps_seconds = ' "$run/setup.txt"; then
    echo "run.sh: $run is complete (setup.txt has lammps_seconds); nothing to resume" >&2
    exit 0
  fi
  check="$run/requested-setup"
  rm -rf "$check"
  "$tool" setup --seed "$seed" "$@" -o "$check"
  if ! cmp -s "$check/setup.txt" "$run/setup.txt"; then
    diffline=$(diff "$run/setup.txt" "$check/setup.txt" | grep '^[<>]' | head -n 2 | tr '\n' ' ' || true)
    rm -rf "$check"
    echo "run.sh: $run/setup.txt differs from the requested setup (< the run's, > requested: $diffline)" >&2
    exit 2
  fi
  rm -rf "$check"
  # The commands must be the same (comments may have changed since).
  if [ ! -f "$run/in.protocol" ] ||
     [ "$(grep -v '^[[:space:]]*#' "$here/in.protocol")" != "$(grep -v '^[[:space:]]*#' "$run/in.protocol")" ]; then
    echo "run.sh: $run/in.protocol: its commands differ from $here/in.protocol's (the run was started by another version)" >&2
    exit 2
  fi
  if [ -f "$run/resume.in" ]; then
    lines=$(sed -n 's/^variable stage_lines equal \([0-9][0-9]*\)$/\1/p' "$run/resume.in")
    keep=$(sed -n 's/^variable restart_file string \(restart\.[0-9]*\.bin\)$/\1/p' "$run/resume.in")
    if [ -z "$lines" ] || [ -z "$keep" ] || [ ! -f "$run/$keep" ]; then
      echo "run.sh: $run/resume.in: no stage_lines or no restart file it names" >&2
      exit 2
    fi
    # stages.txt: its header and the stages the restart point has done; a
    # stage logged after the restart point is run again.
    awk -v n="$lines" '/^#/ { print; next } { if (++k <= n) print }' "$run/stages.txt" > "$run/stages.txt.tmp"
    mv "$run/stages.txt.tmp" "$run/stages.txt"
    for f in "$run"/restart.*.bin; do
      [ "$f" = "$run/$keep" ] || rm -f "$f"
    done
    # The work kept: each earlier segment up to its last restart point.
    prev_start=$(sed -n 's/^segment_start = //p' "$run/timing.txt")
    kept=$(sed -n 's/^kept_seconds = //p' "$run/timing.txt")
    segments=$(( $(sed -n 's/^segments = //p' "$run/timing.txt") + 1 ))
    at=$(stat -c %Y "$run/resume.in")
    [ "$at" -gt "$prev_start" ] && kept=$((kept + at - prev_start))
    lmp_args="-var resume 1"
    log=lammps.resume-$segments.log
    rm -f "$run/stages.csv"
  else
    echo "run.sh: $run has no restart point yet; starting it from the beginning" >&2
    resume=0
  fi
fi
if [ "$resume" = 0 ]; then
  mkdir -p "$run"
  rm -rf "$run/dumps" "$run/stages.txt" "$run/stages.csv" "$run/resume.in" "$run/resume.tmp" "$run"/restart.*.bin \
    "$run"/lammps.resume-*.log
  "$tool" setup --seed "$seed" "$@" -o "$run"
  cp "$here/in.protocol" "$run/in.protocol"
fi
start=$(date +%s)
printf 'segment_start = %s\nkept_seconds = %s\nsegments = %s\n' "$start" "$kept" "$segments" > "$run/timing.txt"
# shellcheck disable=SC2086 # lmp_args and halt are word lists
if ! (cd "$run" && "$lmp" -in in.protocol $lmp_args $halt -log "$log" -screen none -nocite >/dev/null); then
  echo "run.sh: LAMMPS failed; the end of $run/$log:" >&2
  tail -n 5 "$run/$log" >&2
  exit 1
fi
end=$(date +%s)
"$tool" measure "$run"
echo "lammps_seconds = $((kept + end - start))" >> "$run/setup.txt"
lmp_version=$(sed -n 's/^LAMMPS (\(.*\))$/\1/p' "$run/lammps.log" | head -n1)
echo "lammps_version = $lmp_version" >> "$run/setup.txt"
[ "$segments" -gt 1 ] && echo "lammps_segments = $segments" >> "$run/setup.txt"
exit 0
