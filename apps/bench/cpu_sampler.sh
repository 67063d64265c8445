#!/bin/sh
# The CPU time of processes that record none themselves: every INTERVAL seconds
# (default 20), the user + system seconds (/proc/PID/stat utime + stime) of
# every process whose command line matches PATTERN (pgrep -f) are appended to
# OUT.tsv as  epoch  pid  out-dir  cpu-seconds  (out-dir: the process's
# --out-dir argument, or -). A process's last sample is its CPU time to within
# one interval. Runs until stopped; --summary OUT.tsv prints the last sample of
# each process and their sum per out-dir.
#
# Used for the compress-demo binaries older than cpu.txt (docs/ensembles.md):
#   apps/bench/cpu_sampler.sh 'compress-demo .*--out-dir .*run-[0-9]+( |$)' runs/cpu.tsv &
#   apps/bench/cpu_sampler.sh --summary runs/cpu.tsv
set -eu
usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -ge 2 ] || usage
if [ "$1" = "--summary" ]; then
  [ -r "$2" ] || { echo "cpu_sampler.sh: $2: cannot read" >&2; exit 2; }
  printf '%-48s %10s %9s %14s\n' out-dir cpu_s processes sampled_wall_s
  awk -F'\t' 'NF >= 4 { key = $2 "\t" $3; last[key] = $4; if (!(key in first)) first[key] = $1; seen[key] = $1 }
    END {
      for (k in last) { split(k, a, "\t"); total[a[2]] += last[k]; n[a[2]]++; span[a[2]] += seen[k] - first[k] }
      for (d in total) printf "%-48s %10d %9d %14d\n", d, total[d], n[d], span[d]
    }' "$2" | sort
  exit 0
fi
pattern=$1
out=$2
interval=${3:-20}
case $interval in '' | *[!0-9]*) echo "cpu_sampler.sh: INTERVAL must be whole seconds, not '$interval'" >&2; exit 2 ;; esac
[ "$interval" -gt 0 ] || { echo "cpu_sampler.sh: INTERVAL must be at least 1" >&2; exit 2; }
tick=$(getconf CLK_TCK)
: >> "$out" || { echo "cpu_sampler.sh: $out: cannot write" >&2; exit 2; }
while :; do
  for pid in $(pgrep -f "$pattern" || true); do
    [ "$pid" != "$$" ] || continue
    args=$({ tr '\0' '\n' < "/proc/$pid/cmdline"; } 2>/dev/null) || continue
    case $args in *cpu_sampler.sh*) continue ;; esac  # this script and its subshells, whose arguments hold PATTERN
    stat=$({ cat "/proc/$pid/stat"; } 2>/dev/null) || continue
    dir=$(printf '%s\n' "$args" | awk 'prev == "--out-dir" { print; exit } { prev = $0 }')
    # Fields after the command name (which may hold spaces): utime and stime are the 12th and 13th.
    echo "${stat##*) }" | awk -v t="$(date +%s)" -v p="$pid" -v d="${dir:--}" -v k="$tick" \
      '{ printf "%s\t%s\t%s\t%d\n", t, p, d, ($12 + $13) / k }' >> "$out"
  done
  sleep "$interval"
done
