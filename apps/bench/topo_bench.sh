#!/bin/sh
# Issue 15's topology benchmarks in one command: pd-tool's stages (read,
# filtration before and after, persistence, write) on a 75 000-particle
# network (generated: the real one is not in the repository) and the shipped
# paper-size packings, then the exact distances against python3-gudhi's Hera
# on two random all-contested diagrams. Everything runs pinned to one core.
#
#   apps/bench/topo_bench.sh BUILD_DIR [POINTS] [REPS]
#
# BUILD_DIR was configured with -DFORCENET_BUILD_BENCH=ON and has the targets
# gen_contact_network, stage_bench and distance_bench built. POINTS (2000)
# is the size of each random diagram, REPS (11) the repetitions of the stages.
set -eu
build=${1:?usage: topo_bench.sh BUILD_DIR [POINTS] [REPS]}
points=${2:-2000}
reps=${3:-11}
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
pin=""
if command -v taskset >/dev/null 2>&1; then pin="taskset -c 1"; fi
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT INT TERM

# 276 x 276 triangular lattice, two bonds in three kept: 76 176 particles,
# 150 000 contacts, Z = 3.9, 3.5 MB (the real LAMMPS network: 75 000, 150 000, 3.9 MB).
"$build/apps/bench/gen_contact_network" 150000 1 0.3333 > "$scratch/lattice75k.contacts"
echo "== stages, pd-tool diagrams --normalize none --rattlers keep (medians of $reps interleaved runs)"
$pin "$build/apps/bench/stage_bench" --reps "$reps" "$scratch/lattice75k.contacts" \
  "$source_dir/examples/packing2d-rho080.contacts" "$source_dir/examples/packing2d-rho085.contacts" \
  "$source_dir/examples/packing3d-rho064.contacts"
echo "== stages, pd-tool's defaults (--normalize mean --rattlers remove)"
$pin "$build/apps/bench/stage_bench" --reps "$reps" --normalize mean --rattlers remove \
  "$scratch/lattice75k.contacts" "$source_dir/examples/packing2d-rho085.contacts"
echo "== distances: two random diagrams of $points points, all contested (ratio = Hera time / forcenet time)"
$pin "$build/apps/bench/distance_bench" --random "$points" --repeats 1
