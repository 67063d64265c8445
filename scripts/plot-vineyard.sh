#!/usr/bin/env bash
# Draws the vines of `pd-tool track` (CSV vine,snapshot,birth,death,essential)
# with gnuplot: birth (top panel) and death (bottom panel) against the
# snapshot, one line per vine, coloured by vine.
#
#   scripts/plot-vineyard.sh VINES.csv OUT.png [TITLE] [MIN_SNAPSHOTS]
#   scripts/plot-vineyard.sh VINES.csv OUT.svg [TITLE] [MIN_SNAPSHOTS]
#
# MIN_SNAPSHOTS (default 1) leaves out vines seen in fewer snapshots, so a
# long run is not drowned in points that live for one snapshot. The picture
# format follows OUT's extension.
set -euo pipefail
if (($# < 2)); then
  echo "usage: $0 VINES.csv OUT.png|OUT.svg [TITLE] [MIN_SNAPSHOTS]" >&2
  exit 2
fi
csv=$1 out=$2 title=${3:-$(basename "$1")} min=${4:-1}
command -v gnuplot >/dev/null || { echo "plot-vineyard: gnuplot not found (Debian package gnuplot-nox; scripts/install-deps.sh)" >&2; exit 2; }
[[ -r "$csv" ]] || { echo "plot-vineyard: $csv: cannot read" >&2; exit 2; }
[[ "$min" =~ ^[0-9]+$ ]] || { echo "plot-vineyard: MIN_SNAPSHOTS must be a whole number, got '$min'" >&2; exit 2; }
header=$(head -n 1 "$csv")
if [[ "$header" != vine,snapshot,birth,death* ]]; then
  echo "plot-vineyard: $csv: not the CSV of 'pd-tool track' (header: $header)" >&2
  exit 2
fi
case "${out##*.}" in
  png) terminal="pngcairo size 800,600 font 'sans,10'" ;;
  svg) terminal="svg size 800,600 font 'sans,10'" ;;
  *) echo "plot-vineyard: $out: give a .png or .svg file name" >&2; exit 2 ;;
esac
tmp="$out.tmp.$$" data="$out.data.$$"
trap 'rm -f "$tmp" "$data"' EXIT
# One block per vine (a blank line ends a gnuplot line), vines shorter than
# MIN_SNAPSHOTS dropped; the rows come sorted by vine.
awk -F, -v min="$min" '
  NR == 1 { next }
  $1 != vine { flush(); vine = $1; n = 0 }
  { rows[n++] = $1 " " $2 " " $3 " " $4 }
  function flush(   k) { if (n >= min) { for (k = 0; k < n; ++k) print rows[k]; print "" } }
  END { flush() }' "$csv" >"$data"
if [[ ! -s "$data" ]]; then
  echo "plot-vineyard: $csv: no vine spans $min snapshots" >&2
  exit 2
fi
last=$(awk 'NF { if ($2 > m) m = $2 } END { print m + 0 }' "$data")
{
  echo "set terminal $terminal"
  ((last <= 30)) && echo "set xtics 1"  # snapshots are whole numbers
  echo "set output '$tmp'"
  echo "set multiplot layout 2,1 title \"${title//\"/}\""
  echo "unset key"
  echo "set grid"
  echo "set xlabel 'snapshot'"
  echo "set ylabel 'birth'"
  echo "plot '$data' using 2:3:(int(\$1) % 8 + 1) with linespoints lc variable pt 7 ps 0.4"
  echo "set ylabel 'death'"
  echo "plot '$data' using 2:4:(int(\$1) % 8 + 1) with linespoints lc variable pt 7 ps 0.4"
  echo "unset multiplot"
} | gnuplot
mv -f "$tmp" "$out"
