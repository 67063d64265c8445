#!/usr/bin/env bash
# ThreadSanitizer over forcenet's parallel paths (docs/reliability.md, "Races"):
# builds pd-tool and compress-demo with -fsanitize=thread (the `tsan` preset)
# and runs every threaded code path on small generated inputs:
#   pd-tool batch -j 4, pd-tool distance matrices and distance --series
#   (TBB parallel_for), and
#   compress-demo ensembles with --jobs 2 (worker processes) and --analyze
#   (threads), and one DEM system stepped on two threads (--threads 2).
# Any ThreadSanitizer report fails the run (halt_on_error); so does a result
# that differs from the same command on one thread.
#
# Debian's libtbb is not instrumented: tests/stress/tsan/tbb_tsan_bridge.c
# (LD_PRELOAD, and libtbb's ITT collector) shows TSan its synchronisation, and
# tests/stress/tsan/suppressions.txt drops the two kinds of report it cannot
# (docs/reliability.md says which). A canary with deliberate races, under the
# same bridge and suppressions, must still be reported.
#
#   scripts/tsan.sh            what scripts/test.sh runs as its third stage
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

cmake --preset tsan >/dev/null
cmake --build --preset tsan --target pd-tool compress-demo
pd_tool=$root/build/tsan/apps/pd-tool/pd-tool
compress_demo=$root/build/tsan/apps/compress-demo/compress-demo

work=$(mktemp -d "${TMPDIR:-/tmp}/forcenet-tsan.XXXXXX")
trap 'rm -rf "$work"' EXIT
tsan_dir=$root/tests/stress/tsan
bridge=$root/build/tsan/libtbb_tsan_bridge.so
cc -shared -fPIC -O1 -o "$bridge" "$tsan_dir/tbb_tsan_bridge.c" -ldl
c++ -std=c++20 -O1 -g -fsanitize=thread -o "$root/build/tsan/tsan_canary" "$tsan_dir/canary.cpp" -ltbb -pthread
# halt_on_error: the first report ends the program with exit 66.
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 history_size=4 suppressions=$tsan_dir/suppressions.txt"
# shellcheck disable=SC2054  # sync,fsync is one value (a list of groups), not two elements
tsan_env=(env "LD_PRELOAD=$bridge" "INTEL_LIBITTNOTIFY64=$bridge" INTEL_ITTNOTIFY_GROUPS=sync,fsync)

# Networks: rings of n particles with chords every 4, deterministic forces.
ring() {  # ring N SEED
  awk -v n="$1" -v seed="$2" 'BEGIN {
    s = seed * 7919 + 13; print "# dim 2"; print "# columns: i j force"
    for (i = 0; i < n; i++) { s = (s * 1103515245 + 12345) % 2147483648; print i, (i + 1) % n, 0.05 + (s % 100000) / 40000 }
    for (i = 0; i + 5 < n; i += 4) { s = (s * 1103515245 + 12345) % 2147483648; print i, i + 5, 0.05 + (s % 100000) / 40000 }
  }'
}
dump_local() {  # dump_local SNAPSHOTS: one ring per timestep, LAMMPS dump local
  for ((k = 0; k < $1; k++)); do
    ring $((30 + k % 40)) "$k" | awk -v step=$((100 * k)) '
      /^#/ { next } { row[++m] = $0 }
      END { print "ITEM: TIMESTEP"; print step; print "ITEM: NUMBER OF ENTRIES"; print m
            print "ITEM: BOX BOUNDS pp pp pp"; print "0 100"; print "0 100"; print "-0.5 0.5"
            print "ITEM: ENTRIES index c_cid[1] c_cid[2] c_cpf[1] c_cpf[2] c_cpf[3] c_cpf[4] c_cpf[5]"
            for (r = 1; r <= m; r++) { split(row[r], f, " "); print r, f[1] + 1, f[2] + 1, f[3], 0, 0.1 * f[3], 0, 0.1 * f[3] } }'
  done
}

mkdir -p "$work/in"
for ((k = 0; k < 40; k++)); do ring $((20 + 3 * k)) "$k" >"$work/in/ring-$k.contacts"; done
cp examples/*.contacts examples/*.positions "$work/in/"
dump_local 60 >"$work/run.local"

failures=0
# check NAME COMMAND...: runs it with stderr in a log; fails on a non-zero exit
# or any ThreadSanitizer output.
check() {
  local name=$1; shift
  local log=$work/$name.log start status=0
  start=$(date +%s)
  "${tsan_env[@]}" "$@" >"$work/$name.out" 2>"$log" || status=$?
  if ((status != 0)) || grep -q "ThreadSanitizer" "$log"; then
    echo "tsan.sh: $name: FAILED (exit $status)"
    sed -n '1,80p' "$log"
    failures=$((failures + 1))
  else
    echo "tsan.sh: $name: no report ($(( $(date +%s) - start )) s)"
  fi
}
untimed() {  # untimed CSV: the table without its cpu_seconds and wall_seconds columns
  awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; i++) drop[i] = ($i == "cpu_seconds" || $i == "wall_seconds") }
    { line = ""; n = 0; for (i = 1; i <= NF; i++) if (!drop[i]) line = line (n++ ? OFS : "") $i; print line }' "$1"
}
same() {  # same NAME A B: the threaded result equals the serial one (timings aside)
  if cmp -s <(untimed "$2") <(untimed "$3"); then echo "tsan.sh: $1: identical to one thread"; else
    echo "tsan.sh: $1: differs from one thread ($2 vs $3)"; failures=$((failures + 1)); fi
}

# The detector is not blinded: the canary's races are reported (exit 66).
for race in tbb threads; do
  status=0
  "${tsan_env[@]}" "$root/build/tsan/tsan_canary" "$race" >/dev/null 2>"$work/canary.log" || status=$?
  if ((status == 66)) && grep -q "WARNING: ThreadSanitizer: data race" "$work/canary.log"; then
    echo "tsan.sh: canary ($race): its deliberate race is reported"
  else
    echo "tsan.sh: canary ($race): the deliberate race was NOT reported (exit $status)"; failures=$((failures + 1))
  fi
done

check batch "$pd_tool" batch "$work/in" --out-dir "$work/batch-4" -j 4
check batch-serial "$pd_tool" batch "$work/in" --out-dir "$work/batch-1" -j 1
if diff -r "$work/batch-1" "$work/batch-4" >/dev/null; then echo "tsan.sh: batch: identical to one thread"; else
  echo "tsan.sh: batch: differs from one thread"; failures=$((failures + 1)); fi

# pd-tool series (parallel_pipeline) is not run here: libtbb passes the
# pipeline's items and the end of the pipeline without any notification, so
# every series run is reported, falsely (docs/reliability.md, "Races").

rings=("$work"/in/ring-{0..11}.contacts)
check distance-matrix "$pd_tool" distance --matrix "${rings[@]}" -o "$work/matrix.csv"
check distance-matrix-wasserstein "$pd_tool" distance --matrix --metric wasserstein "${rings[@]}" examples/*.contacts \
  -o "$work/matrix-w.csv"
check distance-series "$pd_tool" distance --series "$work/run.local" -o "$work/distance-series.csv"

# Ensembles: two realizations on two worker processes, then the analysis on
# two threads; the tables must not depend on the number of threads.
demo=(--preset 2d-hertz --size small --rho-max 0.56 --relax-window 1000 --realizations 3 --no-figures)
check ensemble-jobs "$compress_demo" "${demo[@]}" --jobs 2 --analyze --out-dir "$work/ensemble-2"
check ensemble-serial "$compress_demo" "${demo[@]}" --jobs 1 --analyze --out-dir "$work/ensemble-1"
for table in "$work"/ensemble-1/tables/*.csv; do
  same "ensemble $(basename "$table")" "$table" "$work/ensemble-2/tables/$(basename "$table")"
done

# One system on two threads (the DEM's threaded step, --threads), dense enough
# at its end (Z 3.6, walls pressed) that pairs cross between the threads'
# particles: the checkpoint, every snapshot and the stage table (timings
# aside) must be those of one thread.
dem=(--preset 2d-hertz --size small --rho-max 0.84 --relax-window 500 --no-topology)
check dem-threads-2 "$compress_demo" "${dem[@]}" --threads 2 --out-dir "$work/dem-2"
check dem-threads-1 "$compress_demo" "${dem[@]}" --threads 1 --out-dir "$work/dem-1"
dem_same=1
for f in "$work"/dem-1/checkpoint.bin "$work"/dem-1/stage-*; do
  cmp -s "$f" "$work/dem-2/$(basename "$f")" || { dem_same=0; echo "tsan.sh: dem-threads: $(basename "$f") differs"; }
done
if ((dem_same)) && [ -f "$work/dem-1/stage-017.contacts" ]; then
  same "dem-threads stages.csv" "$work/dem-1/stages.csv" "$work/dem-2/stages.csv"
else
  echo "tsan.sh: dem-threads: differs from one thread (or stopped early)"; failures=$((failures + 1))
fi

if ((failures)); then echo "tsan.sh: $failures check(s) failed"; exit 1; fi
echo "tsan.sh: every parallel path ran without a ThreadSanitizer report"
