#!/usr/bin/env bash
# Draws one training curve per seed (evaluation return against timesteps) from progress.csv files.
# Usage: [REF="VALUE=LABEL"] bench/rl_seed_plot.sh OUT_PNG TITLE LABEL=progress.csv [LABEL=progress.csv ...]
# REF draws a dashed horizontal line, e.g. the paper's median.
set -euo pipefail
png=$1; title=$2; shift 2
tmp=$(mktemp -d)
plot=""
i=0
for spec in "$@"; do
  label=${spec%%=*}; csv=${spec#*=}
  # timesteps (column 2) and the evaluation return (column 5), on the rows that evaluated.
  awk -F, 'NR > 1 && $5 != "" {print $2, $5}' "$csv" > "$tmp/$i.dat"
  plot+="${plot:+, }\"$tmp/$i.dat\" using 1:2 with lines lw 2 title \"$label\""
  i=$((i + 1))
done
if [[ -n ${REF:-} ]]; then
  plot+=", ${REF%%=*} with lines dt 2 lw 1.5 lc rgb \"#555555\" title \"${REF#*=}\""
fi
source "$(dirname "$0")/rl_plot_preamble.sh"
gnuplot <<GP
$(rl_plot_preamble "$png" "$title")
set key at graph 0.99, graph 0.68 right top opaque box
set autoscale xfix
plot $plot
GP
rm -rf "$tmp"
