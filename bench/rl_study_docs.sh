#!/usr/bin/env bash
# Regenerates the study's part of docs/rl_results.md: the report (tables, figures, histories) and the
# commands (jobs.txt) into docs/results/rl/study, and its tables between the page's "study tables" markers.
# Usage: bench/rl_study_docs.sh RUNS
set -euo pipefail
runs=${1:?usage: rl_study_docs.sh RUNS}
root=$(cd "$(dirname "$0")/.." && pwd)
out=$root/docs/results/rl/study
/usr/bin/python3 "$root/bench/rl_study_report.py" "$runs" "$out" > /dev/null
# Every run's command, after its name, with the binary written as sges.
bash "$root/bench/rl_study.sh" plan | sed 's|^\([^ ]*\) [^ ]* |\1 sges |' > "$out/jobs.txt"
/usr/bin/python3 - "$root/docs/rl_results.md" "$out/tables.md" <<'PY'
import re, sys
page, tables = sys.argv[1], open(sys.argv[2]).read().strip()
text = open(page).read()
begin, end = "<!-- study tables begin -->", "<!-- study tables end -->"
# The report's headings become the page's third level.
tables = re.sub(r"^## ", "### ", tables, flags=re.M)
text = text[: text.index(begin) + len(begin)] + "\n" + tables + "\n" + text[text.index(end):]
open(page, "w").write(text)
PY
