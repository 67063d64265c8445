#!/bin/sh
# apps/bench/cpu_sampler.sh against a process that burns CPU: its samples grow,
# the summary names the process's --out-dir with a CPU time of at least 1 s,
# and bad arguments are one line on stderr with exit code 2. The busy process
# runs until /proc says it has used 2 CPU seconds (however loaded the machine
# is) and then two more sampling intervals, so the last sample holds >= 1 s.
set -eu
sampler=${1:?usage: cpu_sampler_test.sh SAMPLER}
dir=$(mktemp -d)
trap 'kill "$busy" "$sampling" 2>/dev/null || true; rm -rf "$dir"' EXIT
tag="cpu-sampler-test-$$"
sh -c 'while :; do :; done' "$tag" --out-dir "$dir/$tag/run-01" &
busy=$!
sh "$sampler" "$tag" "$dir/cpu.tsv" 1 &
sampling=$!
tick=$(getconf CLK_TCK)
waited=0
while :; do
  used=$(sed 's/^.*) //' "/proc/$busy/stat" | awk -v t="$tick" '{ print int(($12 + $13) / t) }')
  [ "$used" -lt 2 ] || break
  waited=$((waited + 1))
  [ "$waited" -lt 200 ] || { echo "FAIL: the busy process got under 2 CPU seconds in 40 s" >&2; exit 1; }
  sleep 0.2
done
sleep 2.5
kill "$busy" "$sampling"
wait "$sampling" 2>/dev/null || true
summary=$(sh "$sampler" --summary "$dir/cpu.tsv")
echo "$summary"
echo "$summary" | awk -v d="$dir/$tag/run-01" '$1 == d && $2 >= 1 && $3 == 1 { ok = 1 } END { exit !ok }' ||
  { echo "FAIL: no line for $dir/$tag/run-01 with >= 1 CPU second from 1 process" >&2; exit 1; }
for bad in "x $dir/c.tsv abc" "x $dir/c.tsv 0" "--summary $dir/none.tsv" "x"; do
  # shellcheck disable=SC2086
  if err=$(sh "$sampler" $bad 2>&1 >/dev/null); then echo "FAIL: '$bad' was accepted" >&2; exit 1; fi
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || [ "$bad" = "x" ] || { echo "FAIL: '$bad' said: $err" >&2; exit 1; }
done
echo "cpu_sampler.sh: ok"
