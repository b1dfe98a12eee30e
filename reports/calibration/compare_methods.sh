#!/usr/bin/env bash
# Method comparison of the mission case (issue 4, "Speed against error"): every search method
# from the same start and bounds on the same suite, each to the first hit of both targets or
# its budget; then the table and the figure (compare_methods.py).
#
#   reports/calibration/compare_methods.sh OUT_DIR [BUDGET] [--quick] [--config FILE] [METHODS...]
#
# Defaults: budget 30 simulations, data/calibrations/li2022.toml, methods surrogate ceres_lm
# ceres_dogleg bobyqa neldermead cobyla direct_l crs2. Each method's campaign goes to
# OUT_DIR/<method>/ (resumable: an existing folder is continued with --resume).
# DEMCAL: the binary (default build/apps/demcal).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
demcal=${DEMCAL:-$root/build/apps/demcal}
out=${1:?usage: compare_methods.sh OUT_DIR [BUDGET] [--quick] [--config FILE] [METHODS...]}
shift
budget=30
if [[ ${1:-} =~ ^[0-9]+$ ]]; then budget=$1; shift; fi
quick=""
config=$root/data/calibrations/li2022.toml
methods=()
while [ $# -gt 0 ]; do
  case $1 in
    --quick) quick=--quick ;;
    --config) config=$2; shift ;;
    *) methods+=("$1") ;;
  esac
  shift
done
[ ${#methods[@]} -gt 0 ] || methods=(surrogate ceres_lm ceres_dogleg bobyqa neldermead cobyla direct_l crs2)
mkdir -p "$out"
# The budget goes into a copy of the configuration (same start, bounds, suite and targets).
cfg=$out/campaign.toml
sed "s|^max_evaluations = .*|max_evaluations = $budget|; s|^material = \"\(.*\)\"|material = \"$(dirname "$config")/\1\"|; s|^targets = \"\(.*\)\"|targets = \"$(dirname "$config")/\1\"|; s|method = { max_evaluations = [0-9]* }|method = { max_evaluations = $budget }|" "$config" > "$cfg"
for m in "${methods[@]}"; do
  resume=""
  [ -f "$out/$m/evaluations.csv" ] && resume=--resume
  echo "== $m" >&2
  "$demcal" calibrate "$cfg" $quick --method "$m" --out "$out/$m" --quiet $resume > "$out/$m.log" 2>&1 || true
  tail -4 "$out/$m.log" >&2
done
/usr/bin/python3 "$root/reports/calibration/compare_methods.py" "$out" "${methods[@]}"
