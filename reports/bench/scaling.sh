#!/usr/bin/env bash
# Cost against particle count: the compress workload tiled side by side (make_tiled.py) to
# 20k, 80k, 320k and 1.28M discs, at 1 thread.
#
#   reports/bench/scaling.sh [STEPS] [REPEATS]       (default 1000 steps, 1 repeat)
#
# Prints, per size, the particle-steps per second (psps, stepping only) and its ratio to the
# 20k figure (the issue's target: within 15 % at every size), the time per pass, and the
# memory per particle (the peak resident set of the process over the particles, with the
# input file's reading included). Results: reports/bench/runs/<date>_scaling/scaling.csv.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
demcal=${DEMCAL:-$root/build/apps/demcal}
steps=${1:-1000}
repeats=${2:-1}
threads=${THREADS:-1}
[ -x "$demcal" ] || { echo "$demcal not found: build demcal first" >&2; exit 2; }
out=$root/reports/bench/runs/$(date +%Y-%m-%d_%H%M%S)_scaling
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
csv=$out/scaling.csv
echo "tiles,particles,steps,repeat,threads,particle_steps_per_second,rebuild_s,pair_forces_s,integrate_s,max_rss_kib" > "$csv"
for tiles in 1 4 16 64; do
  scene=$(/usr/bin/python3 "$root/reports/bench/make_tiled.py" $tiles "$tmp" --steps "$steps")
  for rep in $(seq 1 "$repeats"); do
    /usr/bin/time -f "%M" -o "$tmp/rss" "$demcal" run "$scene" --threads "$threads" --quiet --out "$tmp/run" >/dev/null
    /usr/bin/python3 - "$tmp/run/summary.json" "$tmp/rss" $tiles $rep $threads >> "$csv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); t = s["step_time_by_pass_s"]
rss = open(sys.argv[2]).read().split()[-1]
print(f"{sys.argv[3]},{s['particles']},{s['steps_run']},{sys.argv[4]},{sys.argv[5]},{s['particle_steps_per_second']},"
      f"{t['rebuild']},{t['pair_forces']},{t['integrate']},{rss}")
PY
  done
  rm -f "$tmp"/compress_x*.txt
done
/usr/bin/python3 - "$csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
by = {}
for r in rows:
    by.setdefault(int(r["particles"]), []).append(r)
base = None
print("ns/ps: nanoseconds per particle-step in each pass")
print(f"{'particles':>10} {'psps':>10} {'vs 20k':>7} {'ns/ps pairs':>11} {'integrate':>9} {'rebuild':>8} {'B/particle':>10}")
for n in sorted(by):
    rs = by[n]
    psps = statistics.median(float(r["particle_steps_per_second"]) for r in rs)
    base = base or psps
    steps = int(rs[0]["steps"])
    nsps = lambda key: statistics.median(float(r[key]) for r in rs) / (n * steps) * 1e9
    rss = statistics.median(float(r["max_rss_kib"]) for r in rs) * 1024 / n
    print(f"{n:10d} {psps:10.3g} {psps / base:7.2f} {nsps('pair_forces_s'):11.1f} {nsps('integrate_s'):9.1f} "
          f"{nsps('rebuild_s'):8.1f} {rss:10.0f}")
PY
echo "results: $csv"
