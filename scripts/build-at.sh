#!/usr/bin/env bash
# Builds compress-demo as it was at one commit and copies it out, so that long
# runs continued on another machine use the same binary as the runs they
# continue (run.txt `build = COMMIT`; scripts/long-runs.sh refuses another).
#
#   scripts/build-at.sh COMMIT DEST      e.g. scripts/build-at.sh cb75b42 out/bin/compress-demo
#
# The commit is checked out in a temporary git worktree (the checkout you are
# in is not touched), built there as the release preset builds it (tests off),
# and its compress-demo copied to DEST; the worktree is removed afterwards.
# The build's id (git describe of that clean worktree) is printed, and is the
# `build` line of every run the binary makes.
set -euo pipefail

[ $# = 2 ] || { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//' >&2; exit 2; }
commit=$1
dest=$2
cd "$(dirname "${BASH_SOURCE[0]}")/.."
git rev-parse --verify --quiet "$commit^{commit}" >/dev/null ||
  { echo "build-at.sh: '$commit' is not a commit of this repository" >&2; exit 2; }
tree=$(mktemp -d "${TMPDIR:-/tmp}/forcenet-build-at.XXXXXX")
cleanup() { git worktree remove --force "$tree" >/dev/null 2>&1 || rm -rf "$tree"; }
trap cleanup EXIT
git worktree add --detach --quiet "$tree" "$commit"
launcher=()
[ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ] || launcher=("-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER")
log=$tree.log
if ! (cd "$tree" && cmake --preset release -DFORCENET_BUILD_TESTS=OFF ${launcher[@]+"${launcher[@]}"} &&
  cmake --build --preset release --target compress-demo) >"$log" 2>&1; then
  tail -n 20 "$log" >&2
  echo "build-at.sh: the build of $commit failed (its log: $log)" >&2
  exit 1
fi
rm -f "$log"
mkdir -p "$(dirname "$dest")"
cp "$tree/build/release/apps/compress-demo/compress-demo" "$dest.tmp.$$"
mv "$dest.tmp.$$" "$dest"
id=$(scripts/build-id.sh "$dest")
echo "build-at.sh: $dest is compress-demo of $commit (build = $id)"
