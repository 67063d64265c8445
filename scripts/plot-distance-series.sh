#!/usr/bin/env bash
# Plots the CSV of `pd-tool distance --series DIR` (columns index, file, then
# H<k>_previous and H<k>_first for each homology dimension k) with gnuplot:
# one panel per dimension, distance to the previous snapshot and to the first
# against the snapshot index.
#
#   scripts/plot-distance-series.sh SERIES.csv OUT.png [TITLE]
#   scripts/plot-distance-series.sh SERIES.csv OUT.svg [TITLE]
#
# The picture format follows OUT's extension (png or svg). Infinite distances
# (essential classes that cannot be matched; see docs/distances.md) are not drawn.
set -euo pipefail
if (($# < 2)); then
  echo "usage: $0 SERIES.csv OUT.png|OUT.svg [TITLE]" >&2
  exit 2
fi
csv=$1 out=$2 title=${3:-$(basename "$1")}
command -v gnuplot >/dev/null || { echo "plot-distance-series: gnuplot not found (Debian package gnuplot-nox; scripts/install-deps.sh)" >&2; exit 2; }
[[ -r "$csv" ]] || { echo "plot-distance-series: $csv: cannot read" >&2; exit 2; }
header=$(head -n 1 "$csv")
IFS=, read -r -a columns <<<"$header"
if [[ "${columns[0]:-}" != index || "${columns[1]:-}" != file ]] || (( ${#columns[@]} < 4 )); then
  echo "plot-distance-series: $csv: not the CSV of 'pd-tool distance --series' (header: $header)" >&2
  exit 2
fi
panels=$(( (${#columns[@]} - 2) / 2 ))
case "${out##*.}" in
  png) terminal="pngcairo size 800,$((300 * panels)) font 'sans,10'" ;;
  svg) terminal="svg size 800,$((300 * panels)) font 'sans,10'" ;;
  *) echo "plot-distance-series: $out: give a .png or .svg file name" >&2; exit 2 ;;
esac
# Draw into a temporary file and rename it, so a failure leaves no half picture.
tmp="$out.tmp.$$"
trap 'rm -f "$tmp"' EXIT
{
  echo "set terminal $terminal"
  echo "set output '$tmp'"
  echo "set datafile separator ','"
  echo "set datafile missing ''"
  echo "set multiplot layout $panels,1 title \"${title//\"/}\""
  echo "set key top left"
  echo "set grid"
  echo "set xlabel 'snapshot'"
  for ((k = 0; k < panels; k++)); do
    prev=$((3 + 2 * k)) first=$((4 + 2 * k))
    name=${columns[$((prev - 1))]%_previous}
    echo "set ylabel '$name distance'"
    echo "plot '$csv' every ::1 using 1:(valid($prev) && abs(column($prev)) < 1e300 ? column($prev) : NaN) with linespoints title 'to previous', \\"
    echo "     '' every ::1 using 1:(abs(column($first)) < 1e300 ? column($first) : NaN) with linespoints title 'to first'"
  done
  echo "unset multiplot"
} | gnuplot
mv "$tmp" "$out"
trap - EXIT
echo "plot-distance-series: wrote $out"
