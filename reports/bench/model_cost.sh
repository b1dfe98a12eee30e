#!/usr/bin/env bash
# What the contact and bond models cost, and that the models a scene does not use cost nothing.
#
#   DEMCAL_BASE=/path/to/old/demcal reports/bench/model_cost.sh [REPEATS] [STEPS]
#
# 1. Paired against a base binary (DEMCAL_BASE, e.g. one built from the commit before the
#    contact sub-models): the paper-style scenes of data/bench (settle, compress, bonded) run
#    with both binaries alternately, REPEATS times at 1 thread; printed: the median
#    particle-steps per second (psps) of each and the median of the paired ratios new / base.
# 2. The cost of each model in the new binary, against the same scene without it, on the dense
#    pile of compress.toml (20,000 discs): rolling resistance (rolling_friction = 0.1),
#    rotation-free grains (material rotation = false), a constant dashpot
#    (dashpot_coefficient) instead of the restitution form, the linear law; and parallel
#    against contact bonds on bonded.toml.
# Each run is STEPS steps (default 3000) of the scene; psps is summary.json's stepping-only
# figure. Run it on a quiet machine. Results: reports/bench/runs/<date>_models/models.csv.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
new=${DEMCAL:-$root/build/apps/demcal}
base=${DEMCAL_BASE:-}
repeats=${1:-5}
steps=${2:-3000}
[ -x "$new" ] || { echo "$new not found: build demcal first" >&2; exit 2; }
out=$root/reports/bench/runs/$(date +%Y-%m-%d_%H%M%S)_models
mkdir -p "$out"
csv=$out/models.csv
echo "binary,variant,threads,repeat,particle_steps_per_second" > "$csv"
tmp=$(mktemp -d)
variants=(settle compress bonded compress_rolling compress_fixed_spin compress_dashpot_c
          compress_linear bonded_parallel)
cleanup() { rm -rf "$tmp"; for v in "${variants[@]}"; do rm -f "$root/data/bench/mc_$v.toml"; done; }
trap cleanup EXIT
# Variants written next to the originals so that their relative particle paths still work
# (scene_variants.sh says what each one changes).
. "$root/reports/bench/scene_variants.sh"
b=$root/data/bench
for v in "${variants[@]}"; do write_bench_variant "$v" "$b/mc_$v.toml" "$steps"; done

run() {  # binary variant threads -> psps
  "$1" run "$b/mc_$2.toml" --threads "$3" --quiet --out "$tmp/$2" >/dev/null
  /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['particle_steps_per_second'])" "$tmp/$2/summary.json"
}
for rep in $(seq 1 "$repeats"); do
  if [ -n "$base" ]; then
    for v in settle compress bonded; do
      echo "base,$v,1,$rep,$(run "$base" $v 1)" >> "$csv"
      echo "new,$v,1,$rep,$(run "$new" $v 1)" >> "$csv"
    done
  fi
  for v in compress_rolling compress_fixed_spin compress_dashpot_c compress_linear bonded_parallel; do
    echo "new,$v,1,$rep,$(run "$new" $v 1)" >> "$csv"
  done
  if [ -z "$base" ]; then
    for v in compress bonded; do echo "new,$v,1,$rep,$(run "$new" $v 1)" >> "$csv"; done
  fi
  echo "repeat $rep of $repeats done" >&2
done
/usr/bin/python3 - "$csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
psps = {}
for r in rows:
    psps.setdefault((r["binary"], r["variant"]), {})[r["repeat"]] = float(r["particle_steps_per_second"])
med = {k: statistics.median(v.values()) for k, v in psps.items()}
print("paired against the base binary (1 thread): median psps and median of the paired ratios")
for v in ["settle", "compress", "bonded"]:
    if ("base", v) in psps:
        ratios = [psps[("new", v)][k] / psps[("base", v)][k] for k in psps[("base", v)]]
        print(f"  {v:22s} base {med[('base', v)]:.3e}  new {med[('new', v)]:.3e}  "
              f"new/base {statistics.median(ratios):.3f} (min {min(ratios):.3f}, max {max(ratios):.3f})")
print("cost of each model (new binary, 1 thread): psps and the ratio to the scene without it")
for v, ref in [("compress_rolling", "compress"), ("compress_fixed_spin", "compress"),
               ("compress_dashpot_c", "compress"), ("compress_linear", "compress"),
               ("bonded_parallel", "bonded")]:
    ratios = [psps[("new", v)][k] / psps[("new", ref)][k] for k in psps[("new", v)]]
    print(f"  {v:22s} {med[('new', v)]:.3e}  / {ref}: {statistics.median(ratios):.3f}")
PY
echo "results: $csv"
