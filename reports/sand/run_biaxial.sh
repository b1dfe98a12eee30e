#!/usr/bin/env bash
# The companion sand paper's flexible-membrane biaxial table (Li et al. 2021, Fig. 4) and the
# runs that show which unknown moves it. Results in reports/sand/runs/<name>/ (summary.json,
# peaks.csv, curves/, material.toml as used); the table: reports/sand/biaxial_table.py.
# Usage: reports/sand/run_biaxial.sh [DEMCAL]   (from the repository root; about 15 min on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/../.."
DEMCAL=${1:-./build/apps/demcal}
OUT=reports/sand/runs
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
export OMP_WAIT_POLICY=PASSIVE
SAND=data/materials/li2021_sand.toml
P=0.00005,0.0001,0.0002,0.0003
run() { # name material args...; a run with a summary.json is kept (resumable)
  local name=$1 mat=$2; shift 2
  if [[ -f "$OUT/$name/summary.json" ]]; then echo "== $name: done before, kept"; return; fi
  echo "== $name"
  "$DEMCAL" biaxial "$mat" --pressures "$P" --out "$OUT/$name" --quiet "$@" || echo "($name: exit $?)"
}
variant() { # name sed-expression: a copy of the sand file with one value changed
  sed -e "$2" -e "s/^name = \"li2021_sand\"/name = \"li2021_sand_$1\"/" "$SAND" > "$TMP/$1.toml"
  echo "$TMP/$1.toml"
}
# The paper's case, three specimens.
run membrane "$SAND" --boundary membrane --seeds 3
# The same with the membrane's ends clamped to the platens during the loading (docs/biaxial.md).
run membrane_clamped "$SAND" --boundary membrane --membrane-ends clamped --seeds 3
# ... and with the end pairs anchored (their mean x held by a spring).
run membrane_anchored "$SAND" --boundary membrane --membrane-ends anchored --seeds 3
# Boundary: rigid servo walls on the same specimens (seed 1).
run rigid "$SAND" --boundary rigid
# Membrane stiffness x 10 (a stiffer membrane adds confinement of its own).
run membrane_stiff "$SAND" --boundary membrane --membrane-stiffness 200
# Friction 0.3 of the platens and the membrane (the paper gives its walls the particles' 0.3).
run wall_friction_0.3 "$SAND" --boundary membrane --wall-friction 0.3
# Damping: local 0.1 instead of 0.4.
run damping_0.1 "$(variant damp01 's/^damping_coefficient = 0.4 .*/damping_coefficient = 0.1/')" --boundary membrane
# Specimen density: compacted at 300 Pa instead of 50 Pa (frictionless in both).
run compaction_300Pa "$SAND" --boundary membrane --compaction 0.0003
# Numerics: loading four times slower.
P=0.00005,0.0003 run rate_0.0125 "$SAND" --boundary membrane --strain-rate 0.0125
# Gravity during the test (the specimen's weight per width at t = 1 m is about 213 Pa).
run gravity_10 "$SAND" --boundary membrane --gravity 10
# The paper's preparation read as expansion with particle friction (0.3) instead of frictionless.
run preparation_friction_0.3 "$SAND" --boundary membrane --preparation-friction 0.3
