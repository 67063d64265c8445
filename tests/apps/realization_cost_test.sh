#!/bin/sh
# apps/bench/realization_cost.sh on a made-up ensemble: the step sums of
# stages.csv and refine.csv, the CPU from cpu.txt, from samples that saw every
# process (a reused pid counted as two), none where a process ran unseen or
# cpu.txt has a process killed before it was measured ("- WALL unmeasured"), and
# one-line errors with exit code 2 for bad arguments and a missing column.
set -eu
tool=${1:?usage: realization_cost_test.sh REALIZATION_COST}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
e=$dir/ens
banner='compress-demo 2d-hertz (paper), seed'
for r in 01 02 03 04 05; do
  mkdir -p "$e/run-$r"
  printf 'stage,target_rho,compression_steps,relaxation_steps,total_steps,relax_windows\n0,0.5,100,1000,1100,1\n1,0.52,200,3000,4300,2\n' > "$e/run-$r/stages.csv"
  echo "$banner ${r#0}" > "$e/run-$r/log.txt"
done
printf 'sub_stage,kind,compression_steps,relaxation_steps,total_steps,relax_windows\n4,probe,10,300,4610,2\n6,probe,20,150,4780,1\n' > "$e/run-01/refine.csv"
printf '# one line per worker process\n612.50 700.00 complete\n' > "$e/run-01/cpu.txt"
printf '# one line per worker process\n- 300.00 unmeasured\n500.00 520.00 complete\n' > "$e/run-05/cpu.txt"
for r in 02 03 04 05; do printf 'resuming %s at stage 1\n%s %s\n' "$e/run-$r" "$banner" "${r#0}" >> "$e/run-$r/log.txt"; done
tab=$(printf '\t')
{
  echo "100${tab}11${tab}$e/run-02${tab}40${tab}fresh"
  echo "120${tab}11${tab}$e/run-02${tab}60${tab}fresh"
  echo "200${tab}12${tab}$e/run-02${tab}25${tab}resume"
  echo "100${tab}13${tab}$e/run-03${tab}50${tab}resume"
  echo "100${tab}7${tab}$e/run-04${tab}10${tab}fresh"
  echo "120${tab}7${tab}$e/run-04${tab}20${tab}fresh"
  echo "900${tab}7${tab}$e/run-04${tab}5${tab}resume"
  echo "920${tab}7${tab}$e/run-04${tab}15${tab}resume"
} > "$dir/samples.tsv"
out=$(sh "$tool" "$e" "$dir/samples.tsv")
echo "$out"
expect='realization,stage_compression_steps,stage_relaxation_steps,stage_windows,refine_steps,refine_windows,processes,cpu_seconds,cpu_source
1,300,4000,3,480,3,1,612.5,cpu.txt
2,300,4000,3,0,0,2,85,sampled
3,300,4000,3,0,0,2,,
4,300,4000,3,0,0,2,35,sampled
5,300,4000,3,0,0,2,,'
[ "$out" = "$expect" ] || { printf 'FAIL: expected\n%s\n' "$expect" >&2; exit 1; }
# Without samples only cpu.txt counts.
[ "$(sh "$tool" "$e" | cut -d, -f8 | tr '\n' ' ')" = "cpu_seconds 612.5     " ] || { echo "FAIL: without samples" >&2; exit 1; }
mkdir "$dir/empty"
printf 'stage,compression_steps\n0,1\n' > "$dir/bad.csv"
mkdir -p "$dir/badens/run-01" && cp "$dir/bad.csv" "$dir/badens/run-01/stages.csv"
for bad in "$dir/none" "$dir/empty" "$e $dir/none.tsv" "$dir/badens" "$e $dir/samples.tsv extra"; do
  # shellcheck disable=SC2086
  if err=$(sh "$tool" $bad 2>&1 >/dev/null); then echo "FAIL: '$bad' was accepted" >&2; exit 1; fi
  case $bad in *extra) continue ;; esac  # the usage text
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || { echo "FAIL: '$bad' said: $err" >&2; exit 1; }
done
echo "realization_cost.sh: ok"
