#!/bin/bash
# Regenerate forcenet's example force networks from scratch with LAMMPS:
#   examples/packing2d-rho080.{contacts,positions}   2D, 2000 disks, rho 0.80
#   examples/packing2d-rho085.{contacts,positions}   2D, 2000 disks, rho 0.85
#   examples/packing3d-rho064.{contacts,positions}   3D, 4000 spheres, rho 0.64
#   tests/data/small2d.{contacts,positions}          2D, 200 disks, rho 0.85
# Usage: examples/lammps/make-examples.sh [--only small2d|packing2d|packing3d]...
# Needs lmp (Debian package lammps, GRANULAR) and /usr/bin/python3. LAMMPS writes its
# logs and dumps into a temporary directory (removed at the end unless KEEP_SCRATCH=1);
# only the converted files land in the repository. Runs are serial (one MPI rank).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
LMP="${LMP:-lmp}"
PY="${PYTHON:-/usr/bin/python3}"

only=()
while [ $# -gt 0 ]; do
  case "$1" in
    --only) only+=("$2"); shift 2 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "make-examples.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
want() {
  [ ${#only[@]} -eq 0 ] && return 0
  local x; for x in "${only[@]}"; do [ "$x" = "$1" ] && return 0; done
  return 1
}

command -v "$LMP" >/dev/null || { echo "make-examples.sh: '$LMP' not found (apt-get install lammps)" >&2; exit 1; }
[ -x "$PY" ] || { echo "make-examples.sh: $PY not found" >&2; exit 1; }
lmp_version="$("$LMP" -h 2>/dev/null | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -n1)"
[ -n "$lmp_version" ] || lmp_version="unknown"
if deb="$(dpkg-query -W -f='${Version}' lammps 2>/dev/null)"; then lmp_version="$lmp_version (Debian $deb)"; fi

scratch="$(mktemp -d "${TMPDIR:-/tmp}/forcenet-lammps.XXXXXX")"
cleanup() { if [ "${KEEP_SCRATCH:-0}" = 1 ]; then echo "scratch kept in $scratch"; else rm -rf "$scratch"; fi; }
trap cleanup EXIT

start=$SECONDS
# run NAME SCRIPT [lmp -var args...]: LAMMPS in $scratch/NAME, prints the stage summary
run() {
  local name="$1" script="$2"; shift 2
  local dir="$scratch/$name" t0=$SECONDS
  mkdir -p "$dir"
  echo "== $name: lmp -in examples/lammps/$script $*"
  if ! (cd "$dir" && "$LMP" -in "$here/$script" -var outdir "$dir" -var name "$name" "$@" \
        -log "$dir/log.lammps" -screen none -nocite); then
    echo "make-examples.sh: LAMMPS failed for $name; last lines of its log:" >&2
    tail -n 20 "$dir/log.lammps" >&2 || true
    exit 1
  fi
  grep -E '^(compress to|relaxed at)' "$dir/log.lammps" | sed 's/^/   /'
  echo "   ($name: $((SECONDS - t0)) s wall)"
}
# convert NAME TAG OUTBASE SCRIPT "SYSTEM"
convert() {
  local name="$1" tag="$2" out="$3" script="$4" system="$5" dir="$scratch/$1"
  "$PY" "$here/dump_to_contacts.py" --local "$dir/$tag.local" --atoms "$dir/$tag.atoms" \
    --walls "$dir/$tag.walls" --contacts "$out.contacts" --positions "$out.positions" \
    --system "$system" --script "examples/lammps/$script" --lammps "$lmp_version" | sed 's/^/   /'
}

law="bidisperse 1:1.4, Hertz + Mindlin friction mu=0.5, flat walls"
if want small2d; then
  run small2d in.packing2d -var N 200 -var L 16.5 -var nx 15 -var dumplist 0 0 0 0 0 1
  mkdir -p "$repo/tests/data"
  convert small2d small2d-rho085 "$repo/tests/data/small2d" in.packing2d \
    "2D $law, 200 disks (-var N 200 -var L 16.5 -var nx 15)"
fi
if want packing2d; then
  run packing2d in.packing2d
  convert packing2d packing2d-rho080 "$repo/examples/packing2d-rho080" in.packing2d "2D $law, 2000 disks"
  convert packing2d packing2d-rho085 "$repo/examples/packing2d-rho085" in.packing2d "2D $law, 2000 disks"
fi
if want packing3d; then
  run packing3d in.packing3d
  convert packing3d packing3d-rho064 "$repo/examples/packing3d-rho064" in.packing3d "3D $law, 4000 spheres"
fi

times > "$scratch/times"   # in this shell: a $(times) subshell would not see our children
cpu="$(tail -n1 "$scratch/times" | awk '{split($1,a,/[ms]/); split($2,b,/[ms]/); printf "%.0f", a[1]*60+a[2]+b[1]*60+b[2]}')"
echo "make-examples.sh: done in $((SECONDS - start)) s wall, ${cpu} s CPU (LAMMPS + converter)"
