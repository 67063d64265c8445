#!/usr/bin/env bash
# Every DEM run the reproduction page shows, made again by one compress-demo
# binary, in resumable pieces and in the order that matters most: the paper's
# three systems at the paper's size (10 realizations each, run on past the
# paper's rho_max so that the F_max rule ends their ranges), the readings of
# the contact law at 2000 disks, the 500-particle size checks, the small
# sensitivity study; then the adoption into docs/data and the page.
#
#   scripts/long-runs.sh COMPRESS_DEMO [--jobs N] [--runs DIR] [--bank DIR] [--bank-every MIN] [--list] [STEP ...]
#
# COMPRESS_DEMO is the binary every step uses; copy it out of the build tree
# first (cp build/release/apps/compress-demo/compress-demo out/bin/), so that a
# rebuild during the hours of running cannot swap it between realizations.
# --jobs N: realizations at a time (default 2); --runs DIR: where the run
# directories go (default runs, relative to the repository's root; never
# committed). Every DEM step runs under nice -n 19.
# --bank DIR (default docs/data/long-runs, relative to the repository's root,
# or absolute): the committed bank of the realizations done so far, so that
# the runs continue on another machine, with the binary that made them
# (scripts/build-at.sh COMMIT builds it; another build is refused). Every
# --bank-every MIN minutes (default 10; 0: never) while the steps run, after
# every step, and in the step `bank` (which runs nothing else), each
# realization that finished or that the DEM stopped, and has its
# run-rr/measures.json, is copied there with its small files (run.txt,
# progress.txt, stages.csv, refine.csv, cpu.txt: no snapshot, no
# checkpoint; and machine.txt, the CPU it ran on), and again whenever one of
# those files changes (a later --refine-only), as is every collected
# sensitivity setting; commit DIR. At
# the start, whatever the bank holds that the runs folder lacks is copied back,
# and compress-demo takes such a realization as done (docs/ensembles.md,
# "Banked realizations").
# STEP: one or more of the steps below (default: all, in this order); --list
# prints them with their commands and what each has done so far.
# Each step resumes: compress-demo skips complete realizations and continues
# an interrupted one from its last stage, so the script can be stopped at any
# time (a session's end) and started again with the same arguments. A step
# whose compress-demo fails (e.g. realizations the DEM stopped) does not end
# the chain: the next steps run, --list counts them, and the script exits 1.
# An ensemble whose realizations all finished or were stopped by the DEM is
# not run again (the same binary would stop them at the same step).
# The adopt step runs only when every DEM step is complete; it analyses every
# ensemble with this checkout's compress-demo and --keep-stopped (a realization
# the DEM stopped keeps the stages it completed) and rewrites docs/data
# (ensembles and sensitivity) and docs/reproduction.md. A binary
# older than run-rr/cpu.txt records no CPU time: sample it meanwhile with
#   apps/bench/cpu_sampler.sh 'compress-demo .*--out-dir .*run-[0-9]+( |$)' DIR/cpu-samples.tsv &
# and the adopt step gives DIR/cpu-samples.tsv to reproduce.sh --cpu-samples.
set -euo pipefail

usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//'; }

[ $# -ge 1 ] || { usage >&2; exit 2; }
case "$1" in -h|--help) usage; exit 0 ;; esac
demo=$1
shift
jobs=2
runs=runs
bank=docs/data/long-runs
bank_every=10
list=0
steps=()
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) jobs=${2:?--jobs needs a value}; shift 2 ;;
    --runs) runs=${2:?--runs needs a directory}; shift 2 ;;
    --bank) bank=${2:?--bank needs a directory}; shift 2 ;;
    --bank-every) bank_every=${2:?--bank-every needs minutes}; shift 2 ;;
    --list) list=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "long-runs.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) steps+=("$1"); shift ;;
  esac
done
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "long-runs.sh: --jobs must be a positive integer, not '$jobs'" >&2; exit 2; }
[[ "$bank_every" =~ ^[0-9]+$ ]] || { echo "long-runs.sh: --bank-every must be a whole number of minutes (0: only after each step), not '$bank_every'" >&2; exit 2; }
case "$runs" in /*) echo "long-runs.sh: --runs $runs: give it relative to the repository's root" >&2; exit 2 ;; esac
[ -x "$demo" ] || { echo "long-runs.sh: $demo is not an executable compress-demo" >&2; exit 2; }
demo=$(cd "$(dirname "$demo")" && pwd)/$(basename "$demo")
cd "$(dirname "${BASH_SOURCE[0]}")/.."

realizations=10       # per main system at the paper's size
small_realizations=20
# The longest (spring-none: some 70 min of CPU per realization) last, so that a session that ends
# during the readings loses the least.
readings="spring-lammps-paper slip-translational-paper walls-plexiglass-paper wall-speed-0.1-paper spring-none-paper"
all_steps=(main-2d-hertz readings small main-2d-linear refine-2d-linear main-3d-hertz sensitivity adopt)
[ ${#steps[@]} -gt 0 ] || steps=("${all_steps[@]}")
for s in "${steps[@]}"; do
  case " ${all_steps[*]} bank " in *" $s "*) ;; *) echo "long-runs.sh: unknown step '$s' (steps: ${all_steps[*]}; and bank)" >&2; exit 2 ;; esac
done

rho_max_of() { case $1 in 3d-*) echo 0.75 ;; *) echo 0.95 ;; esac; }
say() { printf '[long-runs %s] %s\n' "$(date -u '+%F %H:%M:%S')" "$*" >&2; }

# main_args PRESET: the paper-size ensemble, as scripts/reproduce.sh runs it in the adopt step.
main_args() {
  printf '%s\n' --preset "$1" --size paper --rho-max "$(rho_max_of "$1")" --realizations "$realizations" \
    --jobs "$jobs" --analyze --keep-stopped --out-dir "$runs/ens-$1-paper"
}
# refine_args PRESET: the main ensemble's seeds to rho 0.84, past the jump, each
# with its refinement of rho_J: the paper-size 2d-linear realizations are
# stopped by the DEM (an overload at rest, rho 0.92-0.94) before the end of
# their run, where the refinement comes; up to 0.84 these runs are theirs,
# bit for bit (reproduce.sh --refined-set checks it).
refine_args() {
  printf '%s\n' --preset "$1" --size paper --rho-max 0.84 --realizations "$realizations" --jobs "$jobs" --analyze \
    --keep-stopped --out-dir "$runs/refine-$1-paper"
}
small_args() {
  printf '%s\n' --preset "$1" --size small --realizations "$small_realizations" --jobs "$jobs" --analyze \
    --keep-stopped --out-dir "$runs/ens-$1-small"
}
# tally DIR: in n_done, n_dem and n_failed, how many realizations in DIR have
# finished (progress.txt says so), how many the DEM stopped in a stage (state =
# failed: stage N ... or failed: refinement sub-stage ...; the same seed and
# binary stop there again) and how many ended by another failure.
tally() {
  local r state
  n_done=0 n_dem=0 n_failed=0
  for r in "$1"/run-*/progress.txt; do
    [ -f "$r" ] || continue
    state=$(sed -n 's/^state = //p' "$r" | tail -n 1)
    case $state in
      finished*) n_done=$((n_done + 1)) ;;
      "failed: stage "*|"failed: refinement sub-stage "*) n_dem=$((n_dem + 1)) ;;
      failed*) n_failed=$((n_failed + 1)) ;;
    esac
  done
}
# under_way DIR: the realizations running now (progress.txt says running and
# its pid is alive), each with its stage, phase and rho, for --list.
under_way() {
  local r pid out=()
  for r in "$1"/run-*/progress.txt; do
    [ -f "$r" ] || continue
    [ "$(sed -n 's/^state = //p' "$r" | tail -n 1)" = running ] || continue
    pid=$(sed -n 's/^pid = //p' "$r" | tail -n 1)
    { [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; } || continue
    out+=("$(basename "$(dirname "$r")") at stage $(sed -n 's/^stage = //p' "$r" | tail -n 1) ($(sed -n 's/^phase = //p' "$r" | tail -n 1)), rho $(sed -n 's/^rho = //p' "$r" | tail -n 1)")
  done
  [ ${#out[@]} = 0 ] && return 0
  local IFS='|'
  printf '; under way: %s' "${out[*]}" | sed 's/|/; /g'
}
# done_of DIR N: "K of N done[, M stopped by the DEM][, F failed otherwise][; under way: ...]".
done_of() {
  tally "$1"
  printf '%s of %s done' "$n_done" "$2"
  [ "$n_dem" = 0 ] || printf ', %s stopped by the DEM' "$n_dem"
  [ "$n_failed" = 0 ] || printf ', %s failed otherwise' "$n_failed"
  under_way "$1"
}
# settled DIR N: every one of the N realizations finished or was stopped by the
# DEM, and at least one was stopped: running the binary again would only repeat
# those stops. The adopt step analyses them with --keep-stopped.
settled() {
  tally "$1"
  [ "$n_dem" -gt 0 ] && [ $((n_done + n_dem)) = "$2" ]
}

# An ensemble whose realizations the DEM stopped exits 1 (and writes no tables):
# the steps after it still run, and the script ends with exit 1 naming it.
failed=()
dem() {
  local what=$1
  shift
  local code=0
  nice -n 19 "$demo" "$@" || code=$?
  [ "$code" != 0 ] || return 0
  failed+=("$what")
  say "$what: compress-demo exited $code (run-rr/log.txt of the realizations it names); going on with the next step"
}

# sensitivity WHAT [SETTING...]: sensitivity.sh on these settings (none: its
# default list); a setting with realizations the DEM stopped makes it exit 1,
# which, like a failing ensemble, does not end the chain.
sensitivity() {
  local what=$1 code=0
  shift
  env "${sensitivity_env[@]}" apps/compress-demo/sensitivity.sh "$demo" "$@" || code=$?
  [ "$code" != 0 ] || return 0
  failed+=("$what")
  say "$what: sensitivity.sh exited $code (settings with realizations the DEM stopped, or failed: see --list); going on"
}

# settings_done SETTING...: each sensitivity setting's finished realizations, and
# "collected" once its tables are in the sensitivity data (sensitivity.sh is done with it).
settings_done() {
  local s n out=()
  for s in "$@"; do
    case $s in *-paper) n=2 ;; *) n=10 ;; esac
    if [ -f "$runs/sensitivity-data/$s/tables/transitions.csv" ]; then
      out+=("$s collected")
    else
      out+=("$s $(done_of "$runs/sensitivity/$s" "$n")")
    fi
  done
  local IFS='|'
  printf '%s' "${out[*]}" | sed 's/|/, /g'
}

settled_note="every realization finished or was stopped by the DEM, which would stop it there again: nothing to run (adopt analyses it with --keep-stopped)"

sensitivity_env=(SENSITIVITY_RUNS="$runs/sensitivity" SENSITIVITY_DATA="$runs/sensitivity-data"
                 SENSITIVITY_JOBS="$jobs" SENSITIVITY_PAPER_REALIZATIONS=2)

# ensemble_step WHAT DIR N ARGS...: one ensemble (N realizations in DIR, made by
# compress-demo ARGS): its command and progress, then, unless --list or every
# realization is settled, the run.
ensemble_step() {
  local what=$1 dir=$2 n=$3
  shift 3
  say "$what: compress-demo $* ($(done_of "$dir" "$n"))"
  [ "$list" = 1 ] && return 0
  if settled "$dir" "$n"; then say "$what: $settled_note"; return 0; fi
  dem "$what" "$@"
}

# The bank (--bank): the small files of every realization that is done.
bank_files=(run.txt progress.txt stages.csv refine.csv cpu.txt measures.json machine.txt)

# done_state RUN_DIR: whether its progress.txt says it finished or that the
# DEM stopped it in a stage (a realization that will not run again).
done_state() {
  case $(sed -n 's/^state = //p' "$1/progress.txt" 2>/dev/null | tail -n 1) in
    finished*|"failed: stage "*|"failed: refinement sub-stage "*) return 0 ;;
  esac
  return 1
}

# cpu_name: this machine's CPU, as /proc/cpuinfo names it (with its family,
# model and MHz: a virtual machine's name alone is often just the vendor's).
cpu_name() {
  awk -F': *' '/^model name/ && !n { n = $2 } /^cpu family/ && !f { f = $2 } /^model[ \t]*:/ && !m { m = $2 }
               /^cpu MHz/ && !h { h = $2 } END { printf "%s (family %s, model %s, %.0f MHz)", n, f, m, h }' /proc/cpuinfo 2>/dev/null ||
    echo unknown
}

# bank_runs [quiet]: copies what is done from the runs folder into the bank,
# and says how much is new (quiet: only when something is). One banker at a
# time (the step's and the one in the background share $runs/.bank.lock).
bank_runs() {
  local e rel run to f n=0 lock tmp=tmp.$BASHPID
  [ -d "$runs" ] || { [ "${1:-}" = quiet ] || say "bank: nothing to bank ($runs does not exist)"; return 0; }
  exec {lock}>"$runs/.bank.lock"
  flock "$lock"
  while IFS= read -r e; do
    e=$(dirname "$e")
    rel=${e#"$runs"/}
    for run in "$e"/run-*; do
      { [ -f "$run/measures.json" ] && done_state "$run"; } || continue
      to=$bank/$rel/${run##*/}
      # The machine it ran on (its cpu.txt's seconds are that machine's): this
      # one, unless it came from the bank with its own.
      [ -f "$run/machine.txt" ] ||
        printf 'cpu = %s\ncores = %s\n' "$(cpu_name)" "$(nproc 2>/dev/null || echo unknown)" > "$run/machine.txt"
      # Banked already, unless one of its files changed since (a refinement
      # run later with --refine-only adds refine.csv and a cpu.txt line).
      local same=1
      for f in "${bank_files[@]}"; do
        [ ! -f "$run/$f" ] || cmp -s "$run/$f" "$to/$f" || { same=0; break; }
      done
      [ "$same" = 0 ] || continue
      mkdir -p "$to"
      for f in "${bank_files[@]}"; do
        [ ! -f "$run/$f" ] || cp "$run/$f" "$to/$f.$tmp"
      done
      for f in "${bank_files[@]}"; do
        [ ! -f "$to/$f.$tmp" ] || mv "$to/$f.$tmp" "$to/$f"
      done
      cp "$e/ensemble.txt" "$bank/$rel/ensemble.txt"
      n=$((n + 1))
    done
  done < <(find "$runs" -name ensemble.txt -not -path "*/sensitivity-data/*" 2>/dev/null | sort)
  # Collected sensitivity settings (their tables and small files), whole.
  local s
  for s in "$runs"/sensitivity-data/*/; do
    [ -f "$s/ensemble.txt" ] || continue
    s=${s%/}
    to=$bank/sensitivity-data/${s##*/}
    if [ ! -d "$to" ] || ! diff -rq "$s" "$to" >/dev/null 2>&1; then
      rm -rf "$to.$tmp" && mkdir -p "$(dirname "$to")" && cp -r "$s" "$to.$tmp" && rm -rf "$to" && mv "$to.$tmp" "$to"
      n=$((n + 1))
    fi
  done
  exec {lock}>&-
  if [ "${1:-}" != quiet ] || [ "$n" != 0 ]; then say "bank: $n new or changed in $bank (commit it)"; fi
}

# restore_runs: what the bank holds and the runs folder lacks, copied back (a
# new machine). A realization the runs folder has with its checkpoint or its
# measures stays as it is.
restore_runs() {
  [ -d "$bank" ] || return 0
  local e rel run to n=0
  while IFS= read -r e; do
    e=$(dirname "$e")
    rel=${e#"$bank"/}
    case $rel in sensitivity-data/*) continue ;; esac
    mkdir -p "$runs/$rel"
    [ -f "$runs/$rel/ensemble.txt" ] || cp "$e/ensemble.txt" "$runs/$rel/ensemble.txt"
    for run in "$e"/run-*; do
      to=$runs/$rel/${run##*/}
      if [ -f "$to/checkpoint.bin" ] || [ -f "$to/measures.json" ]; then continue; fi
      rm -rf "$to" && mkdir -p "$to" && cp "$run"/* "$to/"
      n=$((n + 1))
    done
  done < <(find "$bank" -name ensemble.txt | sort)
  local s
  for s in "$bank"/sensitivity-data/*/; do
    [ -d "$s" ] || continue
    s=${s%/}
    to=$runs/sensitivity-data/${s##*/}
    [ -d "$to" ] && continue
    mkdir -p "$runs/sensitivity-data" && cp -r "$s" "$to"
    n=$((n + 1))
  done
  [ "$n" = 0 ] || say "restore: $n realizations or settings copied from the bank $bank into $runs"
}

run_step() {
  local p args
  case $1 in
    main-*)
      p=${1#main-}
      mapfile -t args < <(main_args "$p")
      ensemble_step "$1" "$runs/ens-$p-paper" "$realizations" "${args[@]}" ;;
    refine-*)
      p=${1#refine-}
      mapfile -t args < <(refine_args "$p")
      ensemble_step "$1" "$runs/refine-$p-paper" "$realizations" "${args[@]}" ;;
    small)
      for p in 2d-hertz 2d-linear 3d-hertz; do
        mapfile -t args < <(small_args "$p")
        ensemble_step "small $p" "$runs/ens-$p-small" "$small_realizations" "${args[@]}"
      done ;;
    readings)
      say "readings: ${sensitivity_env[*]} apps/compress-demo/sensitivity.sh COMPRESS_DEMO $readings"
      # shellcheck disable=SC2086
      [ "$list" = 0 ] || { say "  done: $(settings_done $readings)"; return 0; }
      # shellcheck disable=SC2086
      sensitivity readings $readings ;;
    sensitivity)
      say "sensitivity: ${sensitivity_env[*]} apps/compress-demo/sensitivity.sh COMPRESS_DEMO (its default list) mu-0-paper"
      # shellcheck disable=SC2046
      [ "$list" = 0 ] || { say "  done: $(settings_done $(apps/compress-demo/sensitivity.sh --settings) mu-0-paper)"; return 0; }
      sensitivity sensitivity
      sensitivity "sensitivity mu-0-paper" mu-0-paper ;;
    adopt)
      local checks=() rho=() q
      for q in 2d-hertz 2d-linear 3d-hertz; do
        checks+=(--size-check "$q=$runs/ens-$q-small")
        rho+=(--rho-max "$q=$(rho_max_of "$q")")
      done
      say "adopt: scripts/reproduce.sh --no-build --size paper ${rho[*]} --realizations $realizations --jobs $jobs --out-root $runs ${checks[*]} --refined-set 2d-linear=$runs/refine-2d-linear-paper [--cpu-samples $runs/cpu-samples.tsv, when there]; $runs/sensitivity-data -> docs/data/sensitivity"
      [ "$list" = 1 ] && return 0
      [ -f "$runs/sensitivity-data/preset/tables/transitions.csv" ] ||
        { echo "long-runs.sh: adopt: the sensitivity study is not complete ($runs/sensitivity-data/preset has no tables): run the other steps first" >&2; exit 1; }
      [ -x build/release/apps/report/repro-report ] ||
        { echo "long-runs.sh: adopt: build/release/apps/report/repro-report is not built (cmake --build --preset release --target repro-report)" >&2; exit 1; }
      # Every realization of the six ensembles must be done (finished, or
      # stopped by the DEM): the analysis below runs no DEM step.
      local d n unsettled=()
      for d in "$runs"/ens-{2d-hertz,2d-linear,3d-hertz}-{paper,small} "$runs/refine-2d-linear-paper"; do
        n=$realizations
        case $d in *-small) n=$small_realizations ;; esac
        tally "$d"
        [ $((n_done + n_dem)) = "$n" ] || unsettled+=("$d ($(done_of "$d" "$n"))")
      done
      [ ${#unsettled[@]} = 0 ] ||
        { echo "long-runs.sh: adopt: not every realization is done: ${unsettled[*]}; run the other steps first" >&2; exit 1; }
      # The analysis: this checkout's compress-demo (the DEM binary's analysis
      # is the same code, but it predates --keep-stopped, which analyses the
      # stages of a realization the DEM stopped). The runs' bits are the DEM
      # binary's: every realization is done, so nothing is run again.
      local analyser=$PWD/build/release/apps/compress-demo/compress-demo
      local help=
      [ ! -x "$analyser" ] || help=$("$analyser" --help 2>/dev/null || true)
      [[ "$help" == *--keep-stopped* ]] ||
        { echo "long-runs.sh: adopt: $analyser is not built or predates --keep-stopped (cmake --build --preset release --target compress-demo)" >&2; exit 1; }
      for q in 2d-hertz 2d-linear 3d-hertz; do
        mapfile -t args < <(small_args "$q")
        say "adopt: the size check of $q analysed again: compress-demo ${args[*]} --keep-stopped"
        nice -n 19 "$analyser" "${args[@]}" --keep-stopped
      done
      # The refinement set too: restored from the bank on another machine, it has
      # its realizations but not the tables (tables/refine.csv) reproduce.sh reads.
      mapfile -t args < <(refine_args 2d-linear)
      say "adopt: the refinement set of 2d-linear analysed again: compress-demo ${args[*]}"
      nice -n 19 "$analyser" "${args[@]}"
      # reproduce.sh finds its two programs in a build tree: the analysing binary and the tree's report.
      mkdir -p "$runs/bin/apps/compress-demo" "$runs/bin/apps/report"
      ln -sf "$analyser" "$runs/bin/apps/compress-demo/compress-demo"
      ln -sf "$PWD/build/release/apps/report/repro-report" "$runs/bin/apps/report/repro-report"
      # Collected again by this checkout's sensitivity.sh, so that every setting
      # has the small files it copies now (run-rr/refine.csv and cpu.txt), whichever
      # version of the script collected it when it finished.
      # shellcheck disable=SC2046,SC2086
      env "${sensitivity_env[@]}" apps/compress-demo/sensitivity.sh --collect \
        $(apps/compress-demo/sensitivity.sh --settings) mu-0-paper $readings >/dev/null
      rm -rf docs/data/sensitivity.tmp
      cp -r "$runs/sensitivity-data" docs/data/sensitivity.tmp
      rm -rf docs/data/sensitivity
      mv docs/data/sensitivity.tmp docs/data/sensitivity
      # The ensembles of the old binary go (git keeps them): every one the page
      # reads is made again here, and a separate refinement set is no longer
      # needed (each ensemble refines its own rho_J).
      rm -rf docs/data/ens-* docs/data/refine-*
      # The samples of apps/bench/cpu_sampler.sh, when the binary predates run-rr/cpu.txt:
      # each ensemble's cost.csv then has the CPU of the realizations they saw whole.
      local samples=()
      [ ! -f "$runs/cpu-samples.tsv" ] || samples=(--cpu-samples "$runs/cpu-samples.tsv")
      FORCENET_BUILD_DIR=$runs/bin scripts/reproduce.sh --no-build --size paper \
        "${rho[@]}" --realizations "$realizations" --jobs "$jobs" --out-root "$runs" "${checks[@]}" \
        --refined-set "2d-linear=$runs/refine-2d-linear-paper" ${samples[@]+"${samples[@]}"}
      say "adopt: done; the page's data are in docs/data now, so the bank has served: git rm -r $bank" ;;
  esac
}

# The bank's runs and the ones to come must be one binary's: the build that
# made the banked realizations (their run.txt `build = `) is the only one
# that may continue them (scripts/build-at.sh builds it on a new machine).
dem_steps=0
for s in "${steps[@]}"; do case $s in bank|adopt) ;; *) dem_steps=1 ;; esac; done
if [ "$list" = 0 ] && [ "$dem_steps" = 1 ] && [ -d "$bank" ]; then
  banked_builds=$(find "$bank" -path '*/run-*' -name run.txt -exec sed -n 's/^build = //p' {} + | sort -u | tr '\n' ' ')
  banked_builds=${banked_builds% }
  if [ -n "$banked_builds" ]; then
    mine=$(scripts/build-id.sh "$demo" 2>/dev/null || true)
    if [ "$banked_builds" != "${mine:-unknown}" ]; then
      echo "long-runs.sh: $demo is build ${mine:-unknown}, but the runs banked in $bank were made by $banked_builds: continue them with that binary (scripts/build-at.sh ${banked_builds%% *} out/bin/compress-demo)" >&2
      exit 2
    fi
  fi
fi

if [ "$list" = 1 ]; then
  # What the bank holds (copied into the runs folder at the next start that runs something).
  banked=0 settings=0
  [ ! -d "$bank" ] || banked=$(find "$bank" -name measures.json -path '*/run-*' | wc -l)
  [ ! -d "$bank/sensitivity-data" ] || settings=$(find "$bank/sensitivity-data" -mindepth 1 -maxdepth 1 -type d | wc -l)
  say "bank $bank: $banked realizations, $settings collected sensitivity settings"
else
  restore_runs
  # Between steps too: a step can take hours, and a stop loses what is not banked.
  if [ "$bank_every" -gt 0 ]; then
    # (The banker waits on its sleep, so that when it is stopped it stops the
    # sleep too and leaves no process behind.)
    (
      trap 'kill "$nap" 2>/dev/null; exit 0' TERM
      while :; do
        sleep $((bank_every * 60)) >/dev/null 2>&1 &
        nap=$!
        wait "$nap" || exit 0
        bank_runs quiet
      done
    ) &
    banker=$!
    trap 'kill "$banker" 2>/dev/null || true' EXIT
  fi
fi
for s in "${steps[@]}"; do
  [ "$s" = bank ] || run_step "$s"
  [ "$list" = 1 ] || [ "$s" = adopt ] || bank_runs
done
if [ ${#failed[@]} -gt 0 ]; then
  say "not complete: ${failed[*]} (some realizations failed or were stopped by the DEM: see --list and their run-rr/log.txt)"
  exit 1
fi
[ "$list" = 1 ] || say "done: ${steps[*]}"
