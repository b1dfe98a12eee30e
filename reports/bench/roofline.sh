#!/usr/bin/env bash
# The roofline of demcal's step on this machine (reports/bench/roofline.py says how it counts).
#
#   reports/bench/roofline.sh [STEPS]       (default: each scene's own steps; run from anywhere)
#
# Builds and runs machine_roofline.cpp (STREAM-like bandwidths, FMA, mul/add, sqrt and div
# rates at 1 and 2 threads), runs the settle and compress benchmark scenes (data/bench) at 1
# and 2 threads, and prints, pass by pass, the bytes and flops per particle-step, the time each
# would take at the machine's limits and the fraction of that bound demcal reaches. Run on a
# quiet machine. Results: reports/bench/runs/<date>_roofline/ (machine.csv, the summaries).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
demcal=${DEMCAL:-$root/build/apps/demcal}
steps=${1:-}
[ -x "$demcal" ] || { echo "$demcal not found: build demcal first" >&2; exit 2; }
out=$root/reports/bench/runs/$(date +%Y-%m-%d_%H%M%S)_roofline
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp" "$root"/data/bench/rl_{settle,compress}.toml' EXIT
g++ -O3 -march=native -fopenmp "$root/reports/bench/machine_roofline.cpp" -o "$tmp/machine_roofline"
OMP_NUM_THREADS=2 "$tmp/machine_roofline" > "$out/machine.csv"
cat "$out/machine.csv"
for v in settle compress; do
  if [ -n "$steps" ]; then sed "s/^steps = .*/steps = $steps/" "$root/data/bench/$v.toml"
  else cat "$root/data/bench/$v.toml"; fi > "$root/data/bench/rl_$v.toml"
  for th in 1 2; do
    "$demcal" run "$root/data/bench/rl_$v.toml" --threads $th --quiet --out "$tmp/${v}_$th" >/dev/null
    cp "$tmp/${v}_$th/summary.json" "$out/${v}_${th}_summary.json"
  done
done
/usr/bin/python3 "$root/reports/bench/roofline.py" "$out/machine.csv" "$out"/*_summary.json | tee "$out/roofline.txt"
