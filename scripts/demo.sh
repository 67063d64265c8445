#!/usr/bin/env bash
# The README's first command: install what is missing, build pd-tool and
# compress-demo, analyse a shipped real network (a LAMMPS-made 2D packing:
# summary, diagrams, Betti curves), then run the built-in DEM's compression
# protocol on its small 2D Hertz system, which ends with the topology summary
# of its last snapshot.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

# Only the build's packages; scripts/test.sh adds the test-only ones and reuses
# this build tree.
scripts/install-deps.sh --demo
cmake --preset release -DFORCENET_BUILD_TESTS=OFF >/dev/null
cmake --build --preset release --target pd-tool compress-demo

example=examples/packing2d-rho085.contacts
mkdir -p out
pd_tool=build/release/apps/pd-tool/pd-tool
echo
"$pd_tool" summary "$example" --format text
"$pd_tool" diagrams "$example" -o out/packing2d-rho085.diagrams.json
"$pd_tool" betti "$example" --thresholds 0:3:0.05 -o out/packing2d-rho085.betti.csv
echo "wrote out/packing2d-rho085.diagrams.json (persistence diagrams) and out/packing2d-rho085.betti.csv (Betti curves)"
echo
echo "compress-demo: 2d-hertz, small (500 disks), seed 1 -> out/compress-2d-hertz"
rm -rf out/compress-2d-hertz
build/release/apps/compress-demo/compress-demo --preset 2d-hertz --size small --seed 1 --out-dir out/compress-2d-hertz
