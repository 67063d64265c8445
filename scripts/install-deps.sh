#!/usr/bin/env bash
# Installs the Debian packages forcenet needs, and only those that are
# missing. Safe to run again: with nothing missing it changes nothing and
# takes a fraction of a second.
#
#   scripts/install-deps.sh --demo          what scripts/demo.sh needs: the
#                                           toolchain and the libraries of the build
#   scripts/install-deps.sh                 everything (what scripts/test.sh needs):
#                                           the above, plus the test, fuzzing,
#                                           LAMMPS, MPI, figure, benchmark and
#                                           API-reference packages
#   scripts/install-deps.sh [--demo] --check   list what is missing, exit 1 if anything is
set -euo pipefail

# The build of every library and program (scripts/demo.sh).
build_packages=(
  # toolchain
  g++ cmake ninja-build
  # libraries (all used through their Debian packages, nothing vendored)
  libgudhi-dev libboost-graph-dev libeigen3-dev
  libcli11-dev nlohmann-json3-dev libtbb-dev
  zlib1g-dev   # gzip-compressed inputs
  libfast-float-dev   # the readers parse numbers with fast_float (io/CMakeLists.txt)
  pybind11-dev python3-dev python3-numpy   # the Python package, built by default
)
# Only the tests, benchmarks, fuzzing and reference runs (scripts/test.sh).
test_packages=(
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-gudhi python3-vtk9 python3-pytest python3-matplotlib python3-pandas
  python3-venv python3-pip python3-setuptools   # the Python package's install test
  time        # /usr/bin/time -v for the memory records (docs/reliability.md)
  xvfb xauth  # VTK 9.1 renders only through X: scripts/render-loops.py runs under xvfb-run, which needs xauth
  gnuplot-nox  # the ensemble figures (apps/figures, forcenet-plot) and scripts/plot-distance-series.sh
  # fuzzing (scripts/fuzz.sh): clang with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
  # the LAMMPS GRANULAR reference (examples/lammps, DEM comparisons)
  lammps
  # MPI: compress-demo ensembles under mpirun (FORCENET_WITH_MPI, docs/ensembles.md)
  libopenmpi-dev openmpi-bin
  # the reference implementations the benchmarks compare with (apps/bench,
  # docs/performance.md): Ripser, PHAT, POT's Wasserstein distances
  ripser libphat-dev python3-pot
  doxygen     # the API reference (the Doxygen target of the docs)
)

check=0
packages=("${build_packages[@]}" "${test_packages[@]}")
for arg in "$@"; do
  case $arg in
    --demo) packages=("${build_packages[@]}") ;;
    --check) check=1 ;;
    *) echo "install-deps: unknown option '$arg' (--demo, --check)" >&2; exit 2 ;;
  esac
done

if ! command -v dpkg-query >/dev/null 2>&1; then
  echo "install-deps: this script needs a Debian-based system (dpkg and apt-get); install by hand: ${packages[*]}" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if ((check)); then
  if ((${#missing[@]})); then echo "missing: ${missing[*]}"; exit 1; fi
  echo "all ${#packages[@]} packages present"; exit 0
fi

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then sudo=(sudo); else
    echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 2
  fi
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
