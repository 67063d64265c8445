#!/bin/sh
# The build id of a compress-demo binary: what its runs record in run.txt as
# `build = ID` (the commit it was built from, with "-dirty" for a tree with
# changes), on standard output.
#
#   scripts/build-id.sh COMPRESS_DEMO
#
# A binary whose --version names its build ("..., build ID") is asked that; an
# older one (before 25 December) makes a one-stage run in a temporary folder and
# its run.txt is read. scripts/build-at.sh and scripts/long-runs.sh use it.
# Exit 2 with one line on standard error when COMPRESS_DEMO is not an
# executable or gives no build id.
set -eu
[ $# = 1 ] || { sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
demo=$1
if [ ! -x "$demo" ] || [ -d "$demo" ]; then echo "build-id.sh: $demo is not an executable" >&2; exit 2; fi
id=$("$demo" --version 2>/dev/null | sed -n 's/^compress-demo (forcenet) .*, build \([^ ]*\)$/\1/p' | head -n 1)
if [ -z "$id" ]; then
  probe=$(mktemp -d "${TMPDIR:-/tmp}/forcenet-build-id.XXXXXX")
  "$demo" --preset 2d-hertz --size small --stop-after 1 --no-topology --relax-window 100 \
    --out-dir "$probe/run" >/dev/null 2>&1 || true
  id=$(sed -n 's/^build = //p' "$probe/run/run.txt" 2>/dev/null || true)
  rm -rf "$probe"
fi
[ -n "$id" ] || { echo "build-id.sh: $demo gives no build id (not a compress-demo?)" >&2; exit 2; }
echo "$id"
