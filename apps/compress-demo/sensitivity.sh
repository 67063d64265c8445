#!/bin/sh
# The sensitivity study of issue 16 (docs/sensitivity.md): one ensemble per
# setting of 2d-hertz small, each varying one option from the preset, run one
# after the other at the lowest priority; the small outputs (run.txt,
# stages.csv, progress.txt, refine.csv and cpu.txt of every realization, the ensemble's tables/*.csv) are copied to
# docs/data/sensitivity/SETTING/. A setting whose tables exist is skipped, and
# an interrupted ensemble continues where it stopped (compress-demo resumes
# its realizations), so running the script again continues the study. A
# setting whose realizations all finished or were stopped by the DEM (mu-1:
# the same binary stops them at the same step again) is collected, not run.
# A setting named NAME-paper is NAME's options at the paper's size (2000
# disks, the main ensemble's; e.g. mu-0-paper), compared on the page with the
# main 2d-hertz ensemble rather than the small preset; it is never in the
# default list (a realization costs 10 min or more), and takes
# SENSITIVITY_PAPER_REALIZATIONS realizations (default 2).
# SENSITIVITY_DATA (default docs/data/sensitivity) is where the small outputs
# go and where a finished setting is looked for: a rerun of the whole study on
# a new binary points it elsewhere (scripts/long-runs.sh), so the committed
# study is neither skipped nor overwritten until the new one is adopted.
# Usage: apps/compress-demo/sensitivity.sh COMPRESS_DEMO [SETTING ...]
#        apps/compress-demo/sensitivity.sh --collect [SETTING ...]
#   (run from the top of the clone; default: every setting, in the order below)
#        apps/compress-demo/sensitivity.sh --settings
# --collect runs nothing: it copies what the runs folder holds now (the
# realizations begun so far) into docs/data/sensitivity, so a study that is
# stopped part-way can be committed and shown on the page as it stands.
# --settings prints the default list, one setting a line.
set -eu
demo=${1:?usage: sensitivity.sh COMPRESS_DEMO|--collect [SETTING ...] | --settings}
shift
runs=${SENSITIVITY_RUNS:-out/sensitivity}
data_root=${SENSITIVITY_DATA:-docs/data/sensitivity}
realizations=${SENSITIVITY_REALIZATIONS:-10}
jobs=${SENSITIVITY_JOBS:-1}
all="preset mu-0 rule-literal gamma-t-0 damping-0.05 wall-friction-off mu-0.1 mu-1 restitution-0.3 restitution-0.8
damping-off window-1.5e5 wall-speed-0.5 wall-speed-2 gear start-random"
# The readings of the contact law (docs/sensitivity.md, "The readings not yet tried"): named, not in the
# default list; run them at the paper's size with the -paper suffix.
readings="spring-none spring-lammps slip-translational walls-plexiglass wall-speed-0.1"
if [ "$demo" = "--settings" ]; then
  [ $# -eq 0 ] || { echo "sensitivity.sh: --settings takes no settings" >&2; exit 2; }
  # shellcheck disable=SC2086
  printf '%s\n' $all
  exit 0
fi
[ $# -gt 0 ] || set -- $all

options() {  # setting -> the compress-demo options that differ from the preset
  case $1 in
    *-paper) options "${1%-paper}" ;;
    preset) echo "" ;;
    mu-*) echo "--mu ${1#mu-}" ;;  # mu-1 stops past rho = 0.84 (docs/sensitivity.md)
    rule-literal) echo "--zero-force-rule literal" ;;
    gamma-t-0) echo "--tangential-damping 0" ;;
    damping-off) echo "--damping-limit 0 --dt 0.0035" ;;  # 0: no cap (builds before 2026-12-22 refuse "off"); dt below the uncapped bound 0.00387
    damping-*) echo "--damping-limit ${1#damping-}" ;;
    wall-friction-off) echo "--wall-friction off" ;;
    restitution-*) echo "--restitution ${1#restitution-}" ;;
    window-1.5e5) echo "--relax-window 150000" ;;
    wall-speed-*) echo "--wall-speed-factor ${1#wall-speed-}" ;;
    gear) echo "--integrator gear --dt 0.005 --damping-limit 0.05" ;;  # Gear is unstable at the 0.2 cap (docs/sensitivity.md): compare with damping-0.05
    start-random) echo "--start random" ;;
    spring-none) echo "--spring-at-cap none" ;;
    spring-lammps) echo "--spring-at-cap lammps" ;;
    slip-translational) echo "--slip-velocity translational" ;;
    walls-plexiglass) echo "--wall-material plexiglass" ;;
    *) echo "sensitivity.sh: unknown setting '$1' (known: $all $readings)" >&2; return 2 ;;
  esac
}

# settled DIR: how many realizations in DIR finished or were stopped by the DEM
# in a stage (progress.txt: state = finished, or failed: stage N ... / failed:
# refinement sub-stage ...), when at least one was stopped; else nothing.
settled() {
  n=0
  stopped=0
  for p in "$1"/run-*/progress.txt; do
    [ -f "$p" ] || continue
    case $(sed -n 's/^state = //p' "$p" | tail -n 1) in
      finished*) n=$((n + 1)) ;;
      "failed: stage "*|"failed: refinement sub-stage "*) n=$((n + 1)); stopped=$((stopped + 1)) ;;
    esac
  done
  [ "$stopped" = 0 ] || echo "$n"
}

# Copies a setting's small outputs from the runs folder into docs/data.
collect() {
  src=$runs/$1
  data=$data_root/$1
  [ -f "$src/ensemble.txt" ] || return 0
  mkdir -p "$data"
  cp "$src/ensemble.txt" "$data/"
  if ls "$src"/tables/*.csv >/dev/null 2>&1; then
    mkdir -p "$data/tables"
    cp "$src"/tables/*.csv "$data/tables/"
  fi
  for run in "$src"/run-*; do
    [ -f "$run/stages.csv" ] || continue
    mkdir -p "$data/${run##*/}"
    cp "$run/run.txt" "$run/stages.csv" "$data/${run##*/}/"
    # The refinement's sub-stages, the workers' CPU and the machine they ran on
    # (scripts/long-runs.sh writes it), where the run has them (the page's cost).
    for f in refine.csv cpu.txt machine.txt; do
      [ -f "$run/$f" ] && cp "$run/$f" "$data/${run##*/}/"
    done
    # Why it ended (state = finished, or the DEM's message), for the page.
    [ -f "$run/progress.txt" ] && cp "$run/progress.txt" "$data/${run##*/}/"
  done
  echo "sensitivity.sh: $1: copied to $data"
}

for setting in "$@"; do
  opts=$(options "$setting")
  if [ "$demo" = "--collect" ]; then
    collect "$setting"
    continue
  fi
  data=$data_root/$setting
  if [ -f "$data/tables/transitions.csv" ]; then
    echo "sensitivity.sh: $setting is done ($data)"
    continue
  fi
  size=small
  count=$realizations
  case $setting in *-paper) size=paper; count=${SENSITIVITY_PAPER_REALIZATIONS:-2} ;; esac
  # Every realization finished or stopped by the DEM (which the same binary
  # would stop at the same step again, e.g. mu-1): nothing to run, collect it.
  if [ "$(settled "$runs/$setting")" = "$count" ]; then
    echo "sensitivity.sh: $setting: every realization finished or was stopped by the DEM; nothing to run" >&2
    status=1
    collect "$setting"
    continue
  fi
  echo "sensitivity.sh: $setting: compress-demo --preset 2d-hertz --size $size --realizations $count $opts"
  # shellcheck disable=SC2086
  # A setting whose realizations fail (the DEM stops with a message in each
  # run-rr/log.txt) is reported, what it has is copied, and the study goes on.
  if ! nice -n 19 "$demo" --preset 2d-hertz --size "$size" --realizations "$count" --jobs "$jobs" --analyze \
    --no-figures --out-dir "$runs/$setting" $opts; then
    echo "sensitivity.sh: $setting: some realizations failed (see $runs/$setting/run-*/log.txt); going on" >&2
    status=1
  fi
  collect "$setting"
done
exit "${status:-0}"
