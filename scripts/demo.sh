#!/usr/bin/env bash
# The README's first command: install what is missing, build pd-tool, and run
# the main job on a shipped real network (a LAMMPS-made 2D packing): print a
# short summary and write its persistence diagrams.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target pd-tool

example=examples/packing2d-rho085.contacts
mkdir -p out
pd_tool=build/release/apps/pd-tool/pd-tool
echo
"$pd_tool" summary "$example" --format text
"$pd_tool" diagrams "$example" -o out/packing2d-rho085.diagrams.json
"$pd_tool" betti "$example" --thresholds 0:3:0.05 -o out/packing2d-rho085.betti.csv
echo "wrote out/packing2d-rho085.diagrams.json (persistence diagrams) and out/packing2d-rho085.betti.csv (Betti curves)"
