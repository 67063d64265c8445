#!/bin/sh
# shellcheck disable=SC2015,SC2046,SC2086  # word splitting of the awk sums is intended
# What each realization of an ensemble cost: one CSV row per run-rr, to standard output.
#
#   apps/bench/realization_cost.sh ENSEMBLE_DIR [SAMPLES.tsv]
#
# Columns: realization; the stages' compression and relaxation steps and relaxation
# windows (run-rr/stages.csv `compression_steps`, `relaxation_steps`, `relax_windows`,
# summed); the refinement's steps and windows (run-rr/refine.csv, each sub-stage's
# compression + relaxation steps, and its windows, summed; 0 without refine.csv);
# processes, the compress-demo processes that ran the realization (the
# "compress-demo PRESET (SIZE), seed S" lines of run-rr/log.txt: one, plus one per
# resume); cpu_seconds and cpu_source:
#   cpu.txt  run-rr/cpu.txt, written by the ensemble driver (wait4) for every worker:
#            the sum of its lines, when it has one line per process;
#   sampled  SAMPLES.tsv of apps/bench/cpu_sampler.sh: the last sample of each of
#            the realization's processes, summed, when the sampler saw every one of
#            them (as many processes sampled for its out-dir as log.txt counts); each
#            is short by at most one sampling interval;
#   (empty)  not known: some process ran unseen.
# Only realizations whose stages.csv is there are listed. docs/data/README.md
# ("The cost of a paper-size realization") and docs/performance.md ("Whole
# protocol") use it; bad arguments exit 2 with one line on standard error.
set -eu
usage() { sed -n '3,23p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -ge 1 ] && [ $# -le 2 ] || usage
case $1 in -h | --help) usage ;; esac
dir=${1%/}
samples=${2:-}
[ -d "$dir" ] || { echo "realization_cost.sh: $dir: not a directory" >&2; exit 2; }
[ -z "$samples" ] || [ -r "$samples" ] || { echo "realization_cost.sh: $samples: cannot read" >&2; exit 2; }

# sum_columns FILE NAME... : the sums of the named columns of a CSV with a header.
sum_columns() {
  file=$1
  shift
  awk -F, -v names="$*" -v file="$file" '
    NR == 1 {
      n = split(names, want, " ")
      for (i = 1; i <= n; i++) {
        col[i] = 0
        for (j = 1; j <= NF; j++) if ($j == want[i]) col[i] = j
        if (!col[i]) { printf "realization_cost.sh: %s: no column %s\n", file, want[i] > "/dev/stderr"; bad = 1; exit 2 }
      }
      next
    }
    { for (i = 1; i <= n; i++) s[i] += $(col[i]) }
    END { if (bad) exit 2; line = ""; for (i = 1; i <= n; i++) line = line (i > 1 ? " " : "") sprintf("%.0f", s[i]); print line }' "$file"
}

# The rows are printed at the end, so that an error leaves no partial table.
rows=realization,stage_compression_steps,stage_relaxation_steps,stage_windows,refine_steps,refine_windows,processes,cpu_seconds,cpu_source
found=0
for run in "$dir"/run-*; do
  [ -f "$run/stages.csv" ] || continue
  found=1
  name=$(basename "$run")
  r=$(printf '%s' "${name#run-}" | sed 's/^0*//')
  sums=$(sum_columns "$run/stages.csv" compression_steps relaxation_steps relax_windows) || exit 2
  set -- $sums
  c=$1 x=$2 w=$3
  rs=0 rw=0
  if [ -f "$run/refine.csv" ]; then
    sums=$(sum_columns "$run/refine.csv" compression_steps relaxation_steps relax_windows) || exit 2
    set -- $sums
    rs=$(($1 + $2)) rw=$3
  fi
  procs=0
  [ -f "$run/log.txt" ] && procs=$(grep -c '^compress-demo .*), seed [0-9]' "$run/log.txt" || true)
  cpu='' src=''
  if [ -f "$run/cpu.txt" ]; then
    # A line "- WALL unmeasured" is a process killed before it was measured: no CPU for the realization then.
    set -- $(awk '!/^#/ && NF >= 3 { if ($1 == "-") u++; else s += $1; n++ } END { printf "%.1f %d %d\n", s, n, u }' "$run/cpu.txt")
    if [ "$2" -ge "$procs" ] && [ "$2" -gt 0 ] && [ "$3" = 0 ]; then cpu=$1 src=cpu.txt; fi
  fi
  if [ -z "$cpu" ] && [ -n "$samples" ] && [ "$procs" -gt 0 ]; then
    # A process is a (pid, out-dir) whose CPU never falls (a reused pid starts again from 0).
    set -- $(awk -F'\t' -v d="$run" '
      function ends_with(s, t) { return length(s) >= length(t) && substr(s, length(s) - length(t) + 1) == t }
      NF >= 4 && ($3 == d || ends_with($3, "/" d) || ends_with(d, "/" $3)) {
        k = $2
        if (k in last && $4 + 0 < last[k]) { total += last[k]; n++; delete last[k] }
        last[k] = $4 + 0
      }
      END { for (k in last) { total += last[k]; n++ } printf "%d %d\n", total, n }' "$samples")
    if [ "$2" -eq "$procs" ]; then cpu=$1 src=sampled; fi
  fi
  rows="$rows
$r,$c,$x,$w,$rs,$rw,$procs,$cpu,$src"
done
[ "$found" = 1 ] || { echo "realization_cost.sh: $dir has no run-*/stages.csv" >&2; exit 2; }
printf '%s\n' "$rows"
