#!/usr/bin/env bash
# Draws the Fig. 3-style training curves of bench/rl_paper_runs.sh: median over seeds with a min-max band.
# Usage: bench/rl_plot.sh RUNS_DIR ENV OUT_PNG [TITLE]
set -euo pipefail
runs=$1; env=$2; png=$3; title=${4:-"$env: median over seeds, band = min..max"}
tmp=$(mktemp -d)
python3 "$(dirname "$0")/rl_curves.py" "$runs/$env" "$tmp/curve"
source "$(dirname "$0")/rl_plot_preamble.sh"
gnuplot <<GP
$(rl_plot_preamble "$png" "$title")
set key bottom right
plot "$tmp/curve-es.dat" using 1:3:4 with filledcurves fs transparent solid 0.2 lc rgb "#9400d3" notitle, \
     "$tmp/curve-es.dat" using 1:2 with lines lw 2 lc rgb "#9400d3" title "Vanilla ES (ours)", \
     "$tmp/curve-sges.dat" using 1:3:4 with filledcurves fs transparent solid 0.2 lc rgb "#009e73" notitle, \
     "$tmp/curve-sges.dat" using 1:2 with lines lw 2 lc rgb "#009e73" title "SGES"
GP
rm -rf "$tmp"
