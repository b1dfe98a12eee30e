#!/usr/bin/env bash
# The structure study's tables and figures (README.md here) from the runs of run_structure.sh:
#   reports/shortening/structure/make_results.sh OUT PAPER_ANALYSIS BASE_ENSEMBLE [RESULTS]
# OUT: run_structure.sh's folder; PAPER_ANALYSIS: `demcal analyze` of the paper's snapshots;
# BASE_ENSEMBLE: the paper's model as given with --perturbations (reports/shortening/README.md).
# Every variant of run_structure.sh with a finished ensemble is included, in its order.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:?usage: make_results.sh OUT PAPER_ANALYSIS BASE_ENSEMBLE [RESULTS]}"
paper="${2:?}"
base="${3:?}"
results="${4:-$here/results}"
shared="${SHARED:-$here/../../../../shared}"
python="${PYTHON:-/usr/bin/python3}"
runs=("base=$base")
for name in $(sed -n '/^table() {/,/^}/p' "$here/run_structure.sh" | grep '|' | cut -d'|' -f1); do
  [[ -f "$out/$name/ensemble/ensemble_members.csv" ]] && runs+=("$name=$out/$name")
done
mkdir -p "$results"
"$python" "$here/structure_table.py" --paper "$paper" --paper-snapshots "$shared/data/li2022/snapshots" \
    --out "$results" "${runs[@]}" | tee "$results/structure_table.md"
"$python" "$here/plot_structure.py" "$results"
