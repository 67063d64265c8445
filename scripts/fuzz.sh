#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/, clang, ASan + UBSan) and runs each for
# a fixed number of executions, one at a time, from a corpus seeded with the
# test data and examples and fuzz/seeds, with the dictionaries fuzz/NAME.dict
# (docs/reliability.md records the figures).
#
#   scripts/fuzz.sh                 every harness, 1000000 runs each
#   scripts/fuzz.sh contacts 20000  one harness, 20000 runs
#   scripts/fuzz.sh all 10000       every harness, 10000 runs (scripts/test.sh, stage 4)
#
# Only what the harnesses use is built with clang: forcenet::io,
# forcenet::topology, forcenet::dem (for the checkpoint reader) and the C++ core
# of the Python package's argument conversion (no programs, no tests).
#
# Corpora grow in build/fuzz/corpus/NAME; crashes land in build/fuzz/findings/
# and the run stops with the harness's exit code.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

all=(contacts positions diagram_json lammps fstat persistence input_file checkpoint python_convert)
names=("${all[@]}")
runs=1000000
if (($# >= 1)) && [[ $1 != all ]]; then names=("$1"); fi
if (($# >= 2)); then runs=$2; fi

build=build/fuzz
cmake -S . -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DFORCENET_BUILD_FUZZ=ON \
      -DFORCENET_BUILD_TESTS=OFF -DFORCENET_BUILD_APPS=OFF -DFORCENET_WITH_DEM=ON >/dev/null
# The harnesses' targets by name: "all" would build forcenet::ensemble and
# forcenet::frontend as well, which no harness links.
cmake --build "$build" -j2 --target "${all[@]/#/fuzz_}"

seed() {  # seed NAME FILES...: copies the seeds into the corpus once
  local corpus=$build/corpus/$1; shift
  mkdir -p "$corpus"
  for f in "$@"; do [[ -f $f ]] && cp -n "$f" "$corpus/seed-$(basename "$f")"; done
}
seed contacts tests/data/*.contacts examples/*.contacts examples/interop/*.csv fuzz/seeds/contacts/*
seed positions tests/data/*.positions examples/*.positions
seed diagram_json fuzz/seeds/diagram_json/*
seed lammps fuzz/seeds/lammps/* examples/interop/*.local
seed fstat fuzz/seeds/fstat/* examples/interop/*.fstat
seed persistence tests/data/*.contacts fuzz/seeds/contacts/*
seed input_file fuzz/seeds/input_file/*
seed python_convert fuzz/seeds/python_convert/* fuzz/regressions/python_convert/*
# Checkpoints are binary and follow the format: the harness writes them itself.
FORCENET_FUZZ_WRITE_SEEDS=$build/corpus/checkpoint "$build/fuzz/fuzz_checkpoint" -runs=0 >/dev/null 2>&1

mkdir -p "$build/findings"
for name in "${names[@]}"; do
  echo "== fuzz_$name: $runs runs"
  start=$(date +%s)
  # -max_len 1024: the example packings (100 kB) are kept as seeds but cut
  # (a 3D checkpoint of 8 spheres takes 4.1 kB); -rss_limit_mb guards against
  # memory blow-ups, -timeout flags hangs.
  max_len=1024
  [[ $name == checkpoint ]] && max_len=8192
  log=$build/fuzz_$name.log
  # A dictionary of header items and of counts near the integer limits, so
  # that mutations reach the "count from a header" class (issue 27).
  dict=()
  [[ -f fuzz/$name.dict ]] && dict=(-dict="fuzz/$name.dict")
  [[ $name == persistence && -f fuzz/contacts.dict ]] && dict=(-dict=fuzz/contacts.dict)
  status=0
  "$build/fuzz/fuzz_$name" "$build/corpus/$name" "${dict[@]}" -runs="$runs" -max_len=$max_len -timeout=10 \
      -rss_limit_mb=2048 -artifact_prefix="$build/findings/$name-" -print_final_stats=1 >"$log" 2>&1 || status=$?
  grep -E "^(#[0-9]+ +(INITED|DONE)|Done|stat::(number_of_executed_units|peak_rss_mb)|==[0-9]+==|fuzz finding|SUMMARY)" "$log" || true
  echo "== fuzz_$name: exit $status, $(( $(date +%s) - start )) s, corpus $(ls "$build/corpus/$name" | wc -l) files"
  ((status == 0)) || exit "$status"
done
