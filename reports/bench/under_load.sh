#!/usr/bin/env bash
# demcal's speed on a loaded machine: the compress benchmark (data/bench/compress.toml, 20,000
# discs, 2 threads) alone, and with one CPU-bound busy loop beside it on the 2-core machine.
#
#   reports/bench/under_load.sh [REPEATS] [STEPS]       (default 3 repeats of 4000 steps)
#   DEMCAL_BASE=/path/to/old/demcal reports/bench/under_load.sh    (also the old binary)
#
# Each repeat runs, for each wait policy (unset, as a user runs it; ACTIVE; PASSIVE), the
# quiet run and then the loaded one, so that each loaded/quiet ratio is paired. Printed: the
# median particle-steps per second (psps, summary.json's stepping-only figure) quiet and
# loaded, and the median of the paired ratios. Results: reports/bench/runs/<date>_load/load.csv.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
new=${DEMCAL:-$root/build/apps/demcal}
base=${DEMCAL_BASE:-}
repeats=${1:-3}
steps=${2:-4000}
[ -x "$new" ] || { echo "$new not found: build demcal first" >&2; exit 2; }
out=$root/reports/bench/runs/$(date +%Y-%m-%d_%H%M%S)_load
mkdir -p "$out"
csv=$out/load.csv
echo "binary,policy,load,repeat,particle_steps_per_second" > "$csv"
tmp=$(mktemp -d)
scene=$root/data/bench/ul_compress.toml
busy=""
cleanup() { [ -n "$busy" ] && kill "$busy" 2>/dev/null; rm -rf "$tmp" "$scene"; }
trap cleanup EXIT
sed "s/^steps = .*/steps = $steps/" "$root/data/bench/compress.toml" > "$scene"

run() {  # binary policy -> psps
  local b=$1 p=$2
  if [ "$p" = unset ]; then
    env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT "$b" run "$scene" --threads 2 --quiet --out "$tmp/r" >/dev/null
  else
    env -u GOMP_SPINCOUNT OMP_WAIT_POLICY=$p "$b" run "$scene" --threads 2 --quiet --out "$tmp/r" >/dev/null
  fi
  /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['particle_steps_per_second'])" "$tmp/r/summary.json"
}
binaries=(new)
[ -n "$base" ] && binaries=(base new)
for rep in $(seq 1 "$repeats"); do
  for bn in "${binaries[@]}"; do
    b=$new; [ "$bn" = base ] && b=$base
    for p in unset ACTIVE PASSIVE; do
      echo "$bn,$p,quiet,$rep,$(run "$b" $p)" >> "$csv"
      # One CPU-bound process beside demcal (a shell busy loop), for the loaded run only.
      sh -c 'while :; do :; done' & busy=$!
      sleep 0.5
      echo "$bn,$p,loaded,$rep,$(run "$b" $p)" >> "$csv"
      kill "$busy"; wait "$busy" 2>/dev/null || true; busy=""
    done
  done
  echo "repeat $rep of $repeats done" >&2
done
/usr/bin/python3 - "$csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
v = {}
for r in rows:
    v.setdefault((r["binary"], r["policy"]), {}).setdefault(r["repeat"], {})[r["load"]] = float(r["particle_steps_per_second"])
print("compress, 2 threads, one busy-loop process beside (loaded) or none (quiet)")
print(f"{'binary':6} {'OMP_WAIT_POLICY':16} {'quiet psps':>11} {'loaded psps':>12} {'loaded/quiet':>13}")
for (b, p), reps in sorted(v.items()):
    q = statistics.median(x["quiet"] for x in reps.values())
    l = statistics.median(x["loaded"] for x in reps.values())
    ratio = statistics.median(x["loaded"] / x["quiet"] for x in reps.values())
    print(f"{b:6} {p:16} {q:11.3g} {l:12.3g} {ratio:13.2f}")
PY
echo "results: $csv"
