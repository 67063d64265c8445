#!/usr/bin/env bash
# The paper's reproduction in one command: build compress-demo and repro-report
# (release preset), run the three systems' ensembles with the built-in DEM and
# analyse them, find F_max by the paper's rule, analyse again with that cap,
# copy the small outputs of every ensemble into the repository (--data-dir),
# and write docs/reproduction.md (with its figures) from that copy alone.
#
#   scripts/reproduce.sh [--size small|paper] [--size-for PRESET=SIZE]... [--rho-max PRESET=RHO]...
#                        [--realizations R] [--jobs N]
#                        [--out-root DIR] [--data-dir DIR] [--report FILE] [--figures-dir DIR] [--no-build]
#                        [--paper-check PRESET]... [--size-check NAME=DIR]...
#                        [--extra-command TEXT]... [--cpu-samples FILE] [--refined-set PRESET=DIR]...
#   scripts/reproduce.sh --report-only [--size small|paper] [--size-for PRESET=SIZE]... [--data-dir DIR]
#                        [--report FILE] [--figures-dir DIR] [--size-check PRESET=DIR]...
#
# Defaults: --size small, --realizations 20, --jobs 2, --out-root ./reproduction-runs,
# --data-dir docs/data, --report docs/reproduction.md, --figures-dir docs/figures/reproduction.
# --size-for PRESET=SIZE gives one preset's main ensemble another size than
# --size (e.g. --size small --size-for 2d-hertz=paper: 2d-hertz at the paper's
# size, the others small); an ensemble of a preset at the other size found in
# --data-dir is set beside it as a size check. --rho-max PRESET=RHO runs that
# preset's main ensemble on to RHO instead of the paper's rho_max (e.g. 0.95 in
# 2D, 0.75 in 3D), so that the F_max rule of step 2, not the preset, decides
# where its range ends. --report-only without either
# option takes them from the reproduce.sh line of DATA/commands.txt.
# Relative --data-dir, --report and --figures-dir are relative to the repository's
# root, and the page names them so (no machine's paths on it).
# --data-dir receives, per ensemble, ensemble.txt, tables/ (every CSV and
# analysis.txt) and each run-rr/run.txt, stages.csv, refine.csv and cpu.txt (where the
# run has them: the refinement's sub-stages, the workers' CPU) -- not the snapshots --
# plus commands.txt, the commands shown on the page; repro-report reads only
# that copy, so the page can be regenerated from a clone (--report-only).
# --paper-check PRESET also runs one realization of PRESET at the paper's size
# (seed 1) and sets it beside the main ensemble as a size check; --size-check
# NAME=DIR does the same for an ensemble made elsewhere (analysed with
# compress-demo --analyze). --extra-command adds a line to the page's list of
# commands (e.g. how realizations made elsewhere came into --out-root).
# --report-only --size-check PRESET=DIR adopts an ensemble run later by its
# own compress-demo command (e.g. a paper-size check that takes hours), without
# running the main ensembles again: its small outputs are copied into --data-dir,
# its command (rebuilt from DIR/ensemble.txt) and the --size-check are added to
# commands.txt, and the page is written. DIR must be relative (it is shown).
# --cpu-samples FILE (the samples of apps/bench/cpu_sampler.sh, for a
# compress-demo older than run-rr/cpu.txt) also writes each copied ensemble's
# cost.csv (apps/bench/realization_cost.sh: its realizations' steps and the CPU
# sampled for those whose every process the sampler saw); the page's cost
# section reads it.
# --refined-set PRESET=DIR adopts a refinement set: the main ensemble's seeds
# run by their own compress-demo command to a lower rho_max (each with the
# refinement of its rho_J), for a main ensemble whose realizations the DEM
# stopped before their refinement; their stages must equal the main runs' up
# to there (checked: every column but wall_seconds), and the page's refined
# rho_J of PRESET then comes from DIR (copied to DATA/refine-PRESET-SIZE).
# A rerun skips the realizations that are complete and resumes interrupted
# ones, so the command can be stopped and started again. Every ensemble runs
# with --keep-stopped: a realization the DEM stopped part-way (an overload,
# which the same seed repeats) is analysed over the stages it completed, and
# the page names it (its tables/stopped.csv and run-rr/progress.txt are
# copied). The paper's full ensemble is
# `scripts/reproduce.sh --size paper --realizations 20`.
set -euo pipefail

usage() {
  sed -n '2,60p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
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
refined_sets=()
paper_checks=()
size_for=()
rho_max_for=()
size_given=0
data_dir=docs/data
report_only=0
cpu_samples=
while [ $# -gt 0 ]; do
  case "$1" in
    --size) size=${2:?--size needs a value}; size_given=1; shift 2 ;;
    --size=*) size=${1#*=}; size_given=1; shift ;;
    --size-for) size_for+=("${2:?--size-for needs PRESET=SIZE}"); size_given=1; shift 2 ;;
    --size-for=*) size_for+=("${1#*=}"); size_given=1; shift ;;
    --rho-max) rho_max_for+=("${2:?--rho-max needs PRESET=RHO}"); shift 2 ;;
    --rho-max=*) rho_max_for+=("${1#*=}"); shift ;;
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
    --data-dir) data_dir=${2:?--data-dir needs a value}; shift 2 ;;
    --data-dir=*) data_dir=${1#*=}; shift ;;
    --report-only) report_only=1; build=0; shift ;;
    --paper-check) paper_checks+=("${2:?--paper-check needs a preset}"); shift 2 ;;
    --extra-command) extra+=("${2:?--extra-command needs a value}"); shift 2 ;;
    --size-check) size_checks+=("${2:?--size-check needs NAME=DIR}"); shift 2 ;;
    --refined-set) refined_sets+=("${2:?--refined-set needs PRESET=DIR}"); shift 2 ;;
    --cpu-samples) cpu_samples=${2:?--cpu-samples needs a file}; shift 2 ;;
    --cpu-samples=*) cpu_samples=${1#*=}; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "reproduce.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$size" in small|paper) ;; *) echo "reproduce.sh: --size must be small or paper, not '$size'" >&2; exit 2 ;; esac
[[ "$realizations" =~ ^[1-9][0-9]*$ ]] || { echo "reproduce.sh: --realizations must be a positive integer, not '$realizations'" >&2; exit 2; }
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "reproduce.sh: --jobs must be a positive integer, not '$jobs'" >&2; exit 2; }

if [ -n "$cpu_samples" ]; then
  [ -r "$cpu_samples" ] || { echo "reproduce.sh: --cpu-samples $cpu_samples: cannot read" >&2; exit 2; }
  cpu_samples=$(cd "$(dirname "$cpu_samples")" && pwd)/$(basename "$cpu_samples")
fi
for p in ${paper_checks[@]+"${paper_checks[@]}"}; do
  case "$p" in 2d-hertz|2d-linear|3d-hertz) ;; *) echo "reproduce.sh: --paper-check must be 2d-hertz, 2d-linear or 3d-hertz, not '$p'" >&2; exit 2 ;; esac
done
for c in ${size_for[@]+"${size_for[@]}"}; do
  [[ "$c" =~ ^(2d-hertz|2d-linear|3d-hertz)=(small|paper)$ ]] || { echo "reproduce.sh: --size-for must be PRESET=small or PRESET=paper (PRESET 2d-hertz, 2d-linear or 3d-hertz), not '$c'" >&2; exit 2; }
done
for c in ${rho_max_for[@]+"${rho_max_for[@]}"}; do
  [[ "$c" =~ ^(2d-hertz|2d-linear|3d-hertz)=(0?\.[0-9]+)$ ]] || { echo "reproduce.sh: --rho-max must be PRESET=RHO with RHO a packing fraction such as 0.95 (PRESET 2d-hertz, 2d-linear or 3d-hertz), not '$c'" >&2; exit 2; }
done
for c in ${refined_sets[@]+"${refined_sets[@]}"}; do
  [[ "$c" =~ ^(2d-hertz|2d-linear|3d-hertz)=.+ ]] || { echo "reproduce.sh: --refined-set must be PRESET=DIR, not '$c'" >&2; exit 2; }
  case "${c#*=}" in /*) echo "reproduce.sh: --refined-set $c: give DIR relative to the repository's root (the page shows it)" >&2; exit 2 ;; esac
done
for c in ${size_checks[@]+"${size_checks[@]}"}; do
  [[ "$c" =~ ^(2d-hertz|2d-linear|3d-hertz)=.+ ]] || { echo "reproduce.sh: --size-check must be PRESET=DIR, not '$c'" >&2; exit 2; }
  case "${c#*=}" in /*) echo "reproduce.sh: --size-check $c: give DIR relative to the repository's root (the page shows it)" >&2; exit 2 ;; esac
done

# size_of PRESET: the size of its main ensemble (--size, or its --size-for; the last one given wins).
size_of() {
  local c found=$size
  for c in ${size_for[@]+"${size_for[@]}"}; do
    if [ "${c%%=*}" = "$1" ]; then found=${c#*=}; fi
  done
  printf '%s' "$found"
}
# rho_max_options PRESET: "--rho-max RHO" when --rho-max gave one for PRESET (the last wins), else nothing.
rho_max_options() {
  local c found=
  for c in ${rho_max_for[@]+"${rho_max_for[@]}"}; do
    if [ "${c%%=*}" = "$1" ]; then found=${c#*=}; fi
  done
  [ -z "$found" ] || printf -- '--rho-max %s' "$found"
}
for p in ${paper_checks[@]+"${paper_checks[@]}"}; do
  if [ "$(size_of "$p")" = paper ]; then
    echo "reproduce.sh: --paper-check $p: its main ensemble is already at the paper's size" >&2
    exit 2
  fi
done

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# The report, its figures and the data are named relative to the repository's
# root, on the page too; absolute paths are refused, so that none can reach it.
report=${report:-docs/reproduction.md}
figures_dir=${figures_dir:-docs/figures/reproduction}
for p in "$report" "$figures_dir" "$data_dir"; do
  case "$p" in /*) echo "reproduce.sh: '$p': give --report, --figures-dir and --data-dir relative to the repository's root" >&2; exit 2 ;; esac
done
if [ "$report_only" = 0 ]; then
  mkdir -p "$out_root"
  out_root_abs=$(cd "$out_root" && pwd)
fi
cd "$root"
# --report-only without --size or --size-for: the sizes the data were made
# with (the reproduce.sh line of DATA/commands.txt), so the page comes out as committed.
if [ "$report_only" = 1 ] && [ "$size_given" = 0 ] && [ -f "$data_dir/commands.txt" ]; then
  line=$(grep '^scripts/reproduce.sh ' "$data_dir/commands.txt" | tail -n 1 || true)
  read -ra words <<< "${line%%#*}"
  for ((i = 0; i + 1 < ${#words[@]}; i++)); do
    case "${words[i]}" in
      --size) size=${words[i+1]} ;;
      --size-for) size_for+=("${words[i+1]}") ;;
    esac
  done
  case "$size" in small|paper) ;; *) echo "reproduce.sh: $data_dir/commands.txt: --size '$size' is not small or paper" >&2; exit 2 ;; esac
fi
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
exes=("$repro")
[ "$report_only" = 1 ] || exes+=("$demo")
for exe in "${exes[@]}"; do
  [ -x "$exe" ] || { echo "reproduce.sh: $exe is not built (drop --no-build)" >&2; exit 1; }
done

presets=(2d-hertz 2d-linear 3d-hertz)
data_name() { printf 'ens-%s-%s' "$1" "$2"; }   # PRESET SIZE -> the directory name in OUT and DATA
# The options that choose the sizes, as a command on the page repeats them.
size_options() {
  local c
  printf -- '--size %s' "$size"
  for c in ${size_for[@]+"${size_for[@]}"}; do printf -- ' --size-for %s' "$c"; done
  for c in ${rho_max_for[@]+"${rho_max_for[@]}"}; do printf -- ' --rho-max %s' "$c"; done
}

# ensemble_value DIR KEY: KEY's value in DIR/ensemble.txt (the first), or nothing.
ensemble_value() { sed -n "s/^$2 = //p" "$1/ensemble.txt" | head -n 1; }
# stages_but_wall FILE: a stages.csv without its wall_seconds column (the one
# column two runs of the same bits do not share).
stages_but_wall() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_seconds") w = i }
           { s = ""; for (i = 1; i <= NF; i++) if (i != w) s = s $i ","; print s }' "$1"
}

# copy_small SRC DST: what the page needs of an ensemble, without its snapshots,
# checkpoints and figures (a few hundred kB per ensemble). DST is replaced.
copy_small() {
  local src=$1 dst=$2 run f
  [ -f "$src/tables/transitions.csv" ] || { echo "reproduce.sh: $src has no tables (its analysis failed?)" >&2; exit 1; }
  rm -rf "$dst.tmp"
  mkdir -p "$dst.tmp/tables"
  [ -f "$src/ensemble.txt" ] && cp "$src/ensemble.txt" "$dst.tmp/"
  for f in "$src"/tables/*.csv "$src"/tables/analysis.txt; do
    [ -f "$f" ] && cp "$f" "$dst.tmp/tables/"
  done
  # A capped analysis's run-rr are links to the uncapped runs: copied once, there.
  local copied=0
  for run in "$src"/run-*; do
    [ -d "$run" ] && [ ! -L "$run" ] || continue
    copied=1
    mkdir -p "$dst.tmp/$(basename "$run")"
    for f in run.txt stages.csv refine.csv cpu.txt machine.txt; do
      [ -f "$run/$f" ] && cp "$run/$f" "$dst.tmp/$(basename "$run")/"
    done
    # A realization the DEM stopped (tables/stopped.csv): its progress.txt has the DEM's message.
    if [ -f "$run/progress.txt" ] && grep -q '^state = failed: ' "$run/progress.txt"; then
      cp "$run/progress.txt" "$dst.tmp/$(basename "$run")/"
    fi
  done
  if [ -n "$cpu_samples" ] && [ "$copied" = 1 ]; then
    sh apps/bench/realization_cost.sh "$src" "$cpu_samples" > "$dst.tmp/cost.csv"
  fi
  rm -rf "$dst"
  mv "$dst.tmp" "$dst"
}

if [ "$report_only" = 0 ]; then
  commands=(${extra[@]+"${extra[@]}"})
  ensemble_dir() { printf '%s/%s' "$out_root_abs" "$(data_name "$1" "$(size_of "$1")")"; }
  shown_dir() { printf '%s/%s' "${out_root%/}" "$(data_name "$1" "$(size_of "$1")")"; }

  # 1. The DEM runs and a first analysis (no cap yet: F_max needs all three).
  n=0
  for p in "${presets[@]}"; do
    n=$((n + 1))
    say "[$n/3] $p: $realizations realizations ($(size_of "$p")), $jobs at a time -> $(ensemble_dir "$p")"
    read -ra rho <<< "$(rho_max_options "$p")"
    "$demo" --preset "$p" --size "$(size_of "$p")" ${rho[@]+"${rho[@]}"} --realizations "$realizations" --jobs "$jobs" --analyze \
      --keep-stopped --out-dir "$(ensemble_dir "$p")"
    commands+=("compress-demo --preset $p --size $(size_of "$p")${rho[*]:+ ${rho[*]}} --realizations $realizations --jobs $jobs --analyze --keep-stopped --out-dir $(shown_dir "$p")")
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
  for p in "${presets[@]}"; do
    dir=$(ensemble_dir "$p")
    capped="$dir-fmax"
    read -ra rho <<< "$(rho_max_options "$p")"
    say "$p: analysis with --mean-force-max $fmax in $capped"
    mkdir -p "$capped"
    # A capped directory from an earlier run with other parameters (e.g. another R) is refused by
    # compress-demo: start its analysis afresh (the runs are links, nothing is lost).
    if [ -f "$capped/ensemble.txt" ] && ! "$demo" --preset "$p" --size "$(size_of "$p")" ${rho[@]+"${rho[@]}"} --realizations "$realizations" \
         --jobs "$jobs" --mean-force-max "$fmax" --keep-stopped --out-dir "$capped" --no-figures >/dev/null 2>&1; then
      rm -rf "$capped/tables" "$capped/figures" "$capped/ensemble.txt"
    fi
    for run in "$dir"/run-*; do
      [ -e "$capped/$(basename "$run")" ] || ln -s "../$(basename "$dir")/$(basename "$run")" "$capped/$(basename "$run")"
    done
    "$demo" --preset "$p" --size "$(size_of "$p")" ${rho[@]+"${rho[@]}"} --realizations "$realizations" --jobs "$jobs" --analyze \
      --mean-force-max "$fmax" --keep-stopped --out-dir "$capped"
    commands+=("compress-demo --preset $p --size $(size_of "$p")${rho[*]:+ ${rho[*]}} --realizations $realizations --jobs $jobs --analyze --mean-force-max $fmax --keep-stopped --out-dir $(shown_dir "$p")-fmax   # run-rr: links to $(shown_dir "$p")/run-rr")
  done

  # 4. Size checks: one realization at the paper's size, or ensembles made elsewhere.
  checks=()
  for p in ${paper_checks[@]+"${paper_checks[@]}"}; do
    dir="$out_root_abs/$(data_name "$p" paper)"
    say "$p: one realization at the paper's size -> $dir"
    "$demo" --preset "$p" --size paper --realizations 1 --analyze --keep-stopped --out-dir "$dir"
    commands+=("compress-demo --preset $p --size paper --realizations 1 --analyze --keep-stopped --out-dir ${out_root%/}/$(data_name "$p" paper)   # the size check")
    checks+=("$p=$dir")
  done
  checks+=(${size_checks[@]+"${size_checks[@]}"})

  # 5. The small outputs into the repository: the page is made from them alone.
  say "copying tables, run.txt and stages.csv into $data_dir"
  mkdir -p "$data_dir"
  for p in "${presets[@]}"; do
    copy_small "$(ensemble_dir "$p")" "$data_dir/$(data_name "$p" "$(size_of "$p")")"
    copy_small "$(ensemble_dir "$p")-fmax" "$data_dir/$(data_name "$p" "$(size_of "$p")")-fmax"
  done
  for c in ${checks[@]+"${checks[@]}"}; do
    name=${c%%=*}
    dir=${c#*=}
    csize=$(sed -n 's/^size = //p' "$dir/ensemble.txt" 2>/dev/null || true)
    [ -n "$csize" ] || csize=check
    copy_small "$dir" "$data_dir/$(data_name "$name" "$csize")"
  done
  # 6. Refinement sets: the main runs' seeds to a lower rho_max, with their refinement.
  for c in ${refined_sets[@]+"${refined_sets[@]}"}; do
    name=${c%%=*}
    dir=${c#*=}
    dir=${dir%/}
    kv() { ensemble_value "$dir" "$1"; }
    [ -f "$dir/ensemble.txt" ] && [ -f "$dir/tables/refine.csv" ] ||
      { echo "reproduce.sh: --refined-set $c: $dir has no ensemble.txt or tables/refine.csv (run compress-demo --realizations R --analyze there first)" >&2; exit 1; }
    [ "$(kv preset)" = "$name" ] ||
      { echo "reproduce.sh: --refined-set $c: $dir/ensemble.txt says preset = $(kv preset), not $name" >&2; exit 2; }
    csize=$(kv size)
    [ "$csize" = "$(size_of "$name")" ] ||
      { echo "reproduce.sh: --refined-set $c: $dir is at size '$csize', the main ensemble of $name at $(size_of "$name")" >&2; exit 2; }
    main=$(ensemble_dir "$name")
    for run in "$dir"/run-*; do
      [ -f "$run/stages.csv" ] || continue
      other=$main/$(basename "$run")/stages.csv
      # Every column but wall_seconds, over the refinement set's rows.
      rows=$(wc -l < "$run/stages.csv")
      if [ ! -f "$other" ] || [ "$(stages_but_wall "$run/stages.csv")" != "$(stages_but_wall "$other" | head -n "$rows")" ]; then
        echo "reproduce.sh: --refined-set $c: $run/stages.csv is not the start of $other (a refinement set must rerun the main ensemble's seeds with the same binary and parameters but rho_max)" >&2
        exit 1
      fi
    done
    say "$name: adopting $dir as the refinement of rho_J -> $data_dir/refine-$name-$csize"
    copy_small "$dir" "$data_dir/refine-$name-$csize"
    rmax=$(printf '%g' "$(kv rho_max)")
    commands+=("compress-demo --preset $name --size $csize --rho-max $rmax --realizations $(kv realizations) --jobs $jobs --analyze --keep-stopped --out-dir $dir   # rho_J refined for $name: the main ensemble's seeds to rho $rmax, their stages equal to the main runs' up to there (checked by reproduce.sh --refined-set), each with its refinement")
  done
  {
    for c in "${commands[@]}"; do printf '%s\n' "$c"; done
    printf '%s\n' "scripts/reproduce.sh $(size_options) --realizations $realizations --jobs $jobs --out-root ${out_root%/}$(for p in ${paper_checks[@]+"${paper_checks[@]}"}; do printf ' --paper-check %s' "$p"; done)$(for c in ${size_checks[@]+"${size_checks[@]}"}; do printf ' --size-check %s' "$c"; done)$(for c in ${refined_sets[@]+"${refined_sets[@]}"}; do printf ' --refined-set %s' "$c"; done)   # all of the above, then the copy into $data_dir and this page"
  } > "$data_dir/commands.txt"
fi

# 7. The report, from the copy in the data directory only (relative paths).
[ -f "$data_dir/commands.txt" ] || { echo "reproduce.sh: $data_dir/commands.txt is missing (run without --report-only first)" >&2; exit 1; }

# --report-only --size-check: adopt each ensemble into the data and commands.txt.
if [ "$report_only" = 1 ]; then
  for c in ${size_checks[@]+"${size_checks[@]}"}; do
    name=${c%%=*}
    dir=${c#*=}
    dir=${dir%/}
    kv() { ensemble_value "$dir" "$1"; }
    [ -f "$dir/ensemble.txt" ] && [ -f "$dir/tables/transitions.csv" ] ||
      { echo "reproduce.sh: --size-check $c: $dir has no ensemble.txt or tables/transitions.csv (run compress-demo --realizations R --analyze there first)" >&2; exit 1; }
    [ "$(kv preset)" = "$name" ] ||
      { echo "reproduce.sh: --size-check $c: $dir/ensemble.txt says preset = $(kv preset), not $name" >&2; exit 2; }
    csize=$(kv size)
    [ "$csize" = small ] || [ "$csize" = paper ] ||
      { echo "reproduce.sh: --size-check $c: $dir/ensemble.txt has size = '$csize' (small or paper)" >&2; exit 2; }
    [ "$csize" != "$(size_of "$name")" ] ||
      { echo "reproduce.sh: --size-check $c: $dir is at the main ensemble's size ($csize), not another" >&2; exit 2; }
    say "$name: adopting $dir as the $csize size check -> $data_dir/$(data_name "$name" "$csize")"
    copy_small "$dir" "$data_dir/$(data_name "$name" "$csize")"
    # Its command before the reproduce.sh line (once), and the option on that line (once).
    command="compress-demo --preset $name --size $csize --realizations $(kv realizations) --analyze --out-dir $dir   # a size check, adopted by scripts/reproduce.sh --report-only --size-check $name=$dir"
    {
      grep -v -F -e "--out-dir $dir   # a size check, adopted" "$data_dir/commands.txt" | grep -v '^scripts/reproduce.sh ' || true
      printf '%s\n' "$command"
      line=$(grep '^scripts/reproduce.sh ' "$data_dir/commands.txt" | tail -n 1 || true)
      if [ -n "$line" ]; then
        head=${line%%   #*}
        tail=${line#"$head"}
        case " $head " in *" --size-check $name=$dir "*) ;; *) head="$head --size-check $name=$dir" ;; esac
        printf '%s\n' "$head$tail"
      fi
    } > "$data_dir/commands.txt.tmp"
    mv "$data_dir/commands.txt.tmp" "$data_dir/commands.txt"
  done
fi
args=()
for p in "${presets[@]}"; do
  d="$data_dir/$(data_name "$p" "$(size_of "$p")")"
  [ -f "$d/tables/transitions.csv" ] || { echo "reproduce.sh: $d/tables/transitions.csv is missing" >&2; exit 1; }
  args+=(--system "$p=$d")
done
for p in "${presets[@]}"; do
  d="$data_dir/$(data_name "$p" "$(size_of "$p")")-fmax"
  [ -f "$d/tables/transitions.csv" ] && args+=(--capped "$p=$d")
done
for p in "${presets[@]}"; do
  for csize in small paper check; do
    [ "$csize" = "$(size_of "$p")" ] && continue
    d="$data_dir/$(data_name "$p" "$csize")"
    [ -f "$d/tables/transitions.csv" ] && args+=(--size-check "$p=$d")
  done
done
# rho_J refined (docs/data/README.md, "Refined rho_J"): a separate
# refine-PRESET-SIZE set, when there (--refined-set: made because the
# ensemble's realizations stopped before their refinement), else the
# ensemble's own refinement (compress-demo refines by default,
# tables/refine.csv); one set per preset and size.
for p in "${presets[@]}"; do
  for csize in small paper; do
    for d in "$data_dir/refine-$p-$csize" "$data_dir/$(data_name "$p" "$csize")"; do
      if [ -f "$d/tables/refine.csv" ]; then
        args+=(--refined "$p=$d")
        break
      fi
    done
  done
done
# The sensitivity study (docs/sensitivity.md), when any of it is there.
if [ -d "$data_dir/sensitivity" ] && ls "$data_dir"/sensitivity/*/ensemble.txt >/dev/null 2>&1; then
  args+=(--sensitivity "$data_dir/sensitivity")
fi
say "writing $report (figures in $figures_dir) from $data_dir"
mkdir -p "$(dirname "$report")"
"$repro" "${args[@]}" --commands-file "$data_dir/commands.txt" --draw-figures --figures-dir "$figures_dir" --out "$report"
say "done: $report"
