#!/usr/bin/env bash
# The paper's reproduction in one command: build compress-demo and repro-report
# (release preset), run the three systems' ensembles with the built-in DEM and
# analyse them, find F_max by the paper's rule, analyse again with that cap,
# and write docs/reproduction.md (with its figures) from the tables.
#
#   scripts/reproduce.sh [--size small|paper] [--realizations R] [--jobs N] [--out-root DIR]
#                        [--report FILE] [--figures-dir DIR] [--no-build] [--extra-command TEXT]...
#                        [--size-check NAME=DIR]...
#
# Defaults: --size small, --realizations 20, --jobs 2, --out-root ./reproduction-runs,
# --report docs/reproduction.md, --figures-dir docs/figures/reproduction.
# --extra-command adds a line to the report's list of commands (e.g. how
# realizations made elsewhere came into --out-root). --size-check NAME=DIR
# sets the ensemble in DIR (the same preset at another size, analysed with
# compress-demo --analyze) beside the main one in the report.
# A rerun skips the realizations that are complete and resumes interrupted
# ones, so the command can be stopped and started again. The paper's full
# ensemble is `scripts/reproduce.sh --size paper --realizations 20`.
set -euo pipefail

usage() {
  sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}

size=small
realizations=20
jobs=2
out_root=./reproduction-runs
report=
figures_dir=
build=1
extra=()
size_checks=()
while [ $# -gt 0 ]; do
  case "$1" in
    --size) size=${2:?--size needs a value}; shift 2 ;;
    --size=*) size=${1#*=}; shift ;;
    --realizations) realizations=${2:?--realizations needs a value}; shift 2 ;;
    --realizations=*) realizations=${1#*=}; shift ;;
    --jobs) jobs=${2:?--jobs needs a value}; shift 2 ;;
    --jobs=*) jobs=${1#*=}; shift ;;
    --out-root) out_root=${2:?--out-root needs a value}; shift 2 ;;
    --out-root=*) out_root=${1#*=}; shift ;;
    --report) report=${2:?--report needs a value}; shift 2 ;;
    --report=*) report=${1#*=}; shift ;;
    --figures-dir) figures_dir=${2:?--figures-dir needs a value}; shift 2 ;;
    --figures-dir=*) figures_dir=${1#*=}; shift ;;
    --no-build) build=0; shift ;;
    --extra-command) extra+=("${2:?--extra-command needs a value}"); shift 2 ;;
    --size-check) size_checks+=(--size-check "${2:?--size-check needs NAME=DIR}"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "reproduce.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$size" in small|paper) ;; *) echo "reproduce.sh: --size must be small or paper, not '$size'" >&2; exit 2 ;; esac
[[ "$realizations" =~ ^[1-9][0-9]*$ ]] || { echo "reproduce.sh: --realizations must be a positive integer, not '$realizations'" >&2; exit 2; }
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "reproduce.sh: --jobs must be a positive integer, not '$jobs'" >&2; exit 2; }

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mkdir -p "$out_root"
out_root_abs=$(cd "$out_root" && pwd)
# Paths relative to the repository root, as the report shows them.
report=${report:-docs/reproduction.md}
figures_dir=${figures_dir:-docs/figures/reproduction}
case "$report" in /*) ;; *) report="$PWD/$report" ;; esac
case "$figures_dir" in /*) ;; *) figures_dir="$PWD/$figures_dir" ;; esac
cd "$root"

say() { printf '[reproduce %s] %s\n' "$(date -u +%H:%M:%S)" "$*" >&2; }

# FORCENET_BUILD_DIR: use (and build) another build directory instead of the release preset's.
bindir=${FORCENET_BUILD_DIR:-build/release}
if [ "$build" = 1 ]; then
  say "building compress-demo and repro-report in $bindir"
  scripts/install-deps.sh
  if [ -n "${FORCENET_BUILD_DIR:-}" ]; then
    cmake --build "$bindir" --target compress-demo repro-report
  else
    [ -f build/release/CMakeCache.txt ] || cmake --preset release >/dev/null
    cmake --build --preset release --target compress-demo repro-report
  fi
fi
demo=$bindir/apps/compress-demo/compress-demo
repro=$bindir/apps/report/repro-report
for exe in "$demo" "$repro"; do
  [ -x "$exe" ] || { echo "reproduce.sh: $exe is not built (drop --no-build)" >&2; exit 1; }
done

presets=(2d-hertz 2d-linear 3d-hertz)
commands=(${extra[@]+"${extra[@]}"})
ensemble_dir() { printf '%s/ens-%s-%s' "$out_root_abs" "$1" "$size"; }
shown_dir() { printf '%s/ens-%s-%s' "${out_root%/}" "$1" "$size"; }

# 1. The DEM runs and a first analysis (no cap yet: F_max needs all three).
n=0
for p in "${presets[@]}"; do
  n=$((n + 1))
  say "[$n/3] $p: $realizations realizations ($size), $jobs at a time -> $(ensemble_dir "$p")"
  "$demo" --preset "$p" --size "$size" --realizations "$realizations" --jobs "$jobs" --analyze \
    --out-dir "$(ensemble_dir "$p")"
  commands+=("compress-demo --preset $p --size $size --realizations $realizations --jobs $jobs --analyze --out-dir $(shown_dir "$p")")
done

# 2. F_max by the paper's rule (Sec. III): min over systems of max over rho of <F>.
systems=()
for p in "${presets[@]}"; do systems+=(--system "$p=$(ensemble_dir "$p")"); done
fmax=$("$repro" "${systems[@]}" --print-fmax)
say "F_max = $fmax N (the smallest of the three systems' largest mean force)"

# 3. The analysis again with that cap (the DEM runs are complete and skipped),
#    into a sibling directory whose run-rr entries link to the same
#    realizations: the first analysis keeps the whole runs (the paper's rho
#    range) for the report's figures, the capped one has the tables and figures
#    under the paper's F_max rule. Both analyses read the same runs, so
#    no DEM step is repeated.
capped_args=()
for p in "${presets[@]}"; do
  dir=$(ensemble_dir "$p")
  capped="$dir-fmax"
  say "$p: analysis with --mean-force-max $fmax in $capped"
  mkdir -p "$capped"
  # A capped directory from an earlier run with other parameters (e.g. another R) is refused by
  # compress-demo: start its analysis afresh (the runs are links, nothing is lost).
  if [ -f "$capped/ensemble.txt" ] && ! "$demo" --preset "$p" --size "$size" --realizations "$realizations" \
       --jobs "$jobs" --mean-force-max "$fmax" --out-dir "$capped" --no-figures >/dev/null 2>&1; then
    rm -rf "$capped/tables" "$capped/figures" "$capped/ensemble.txt"
  fi
  for run in "$dir"/run-*; do
    [ -e "$capped/$(basename "$run")" ] || ln -s "../$(basename "$dir")/$(basename "$run")" "$capped/$(basename "$run")"
  done
  "$demo" --preset "$p" --size "$size" --realizations "$realizations" --jobs "$jobs" --analyze \
    --mean-force-max "$fmax" --out-dir "$capped"
  commands+=("compress-demo --preset $p --size $size --realizations $realizations --jobs $jobs --analyze --mean-force-max $fmax --out-dir $(shown_dir "$p")-fmax   # run-rr: links to $(shown_dir "$p")/run-rr")
  capped_args+=(--capped "$p=$capped")
done

# 4. The report.
cmd_args=()
for c in "${commands[@]}"; do cmd_args+=(--command "$c"); done
cmd_args+=(--command "repro-report ... --out docs/reproduction.md   # this page (scripts/reproduce.sh --size $size --realizations $realizations --jobs $jobs)")
say "writing $report (figures in $figures_dir)"
"$repro" "${systems[@]}" "${capped_args[@]}" ${size_checks[@]+"${size_checks[@]}"} --out "$report" --figures-dir "$figures_dir" "${cmd_args[@]}"
say "done: $report"
