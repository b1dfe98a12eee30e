#!/usr/bin/env bash
# What users wait for, with two binaries on the same machine, alternately (wall seconds of the
# whole command, as a user sees it; 2 cores, demcal's default threads).
#
#   DEMCAL_BASE=/path/to/old/demcal reports/bench/user_times.sh [REPEATS] [JOBS...]
#
# JOBS (default: biaxial_fast main_job shortening_20km sand_2cm):
#   biaxial_fast    demcal biaxial data/materials/li2022.toml --profile fast
#   biaxial_paper   the same, --profile paper
#   main_job        the README's main job: demcal calibrate data/calibrations/li2022.toml --quick
#   shortening_20km the paper's 20 km shortening from ../shared/data/li2022/init5km_xyr.dat
#   sand_2cm        the first 2 cm of the sand sandbox (data/shortening/li2021_sand.toml,
#                   122,530 grains; its settling included)
#   sand_full       the whole sand sandbox (16 cm; about half an hour)
# Results: reports/bench/runs/<date>_user/user_times.csv, and a table of medians and ratios.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
new=${DEMCAL:-$root/build/apps/demcal}
base=${DEMCAL_BASE:-}
repeats=${1:-1}
shift || true
jobs=("$@")
[ ${#jobs[@]} -eq 0 ] && jobs=(biaxial_fast main_job shortening_20km sand_2cm)
[ -x "$new" ] || { echo "$new not found: build demcal first" >&2; exit 2; }
out=$root/reports/bench/runs/$(date +%Y-%m-%d_%H%M%S)_user
mkdir -p "$out"
csv=$out/user_times.csv
echo "binary,job,repeat,wall_s" > "$csv"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
shared=${DEMCAL_SHARED_DIR:-$root/../shared}
cd "$root"
job() {  # binary job
  local b=$1 o=$tmp/$2
  rm -rf "$o"
  case $2 in
    biaxial_fast) "$b" biaxial data/materials/li2022.toml --profile fast --out "$o" ;;
    biaxial_paper) "$b" biaxial data/materials/li2022.toml --profile paper --out "$o" ;;
    main_job) "$b" calibrate data/calibrations/li2022.toml --quick --out "$o" ;;
    shortening_20km) "$b" shortening data/shortening/li2022.toml --from "$shared/data/li2022/init5km_xyr.dat" --out "$o" ;;
    sand_2cm) "$b" shortening data/shortening/li2021_sand.toml --total-shortening 0.02 --out "$o" ;;
    sand_full) "$b" shortening data/shortening/li2021_sand.toml --out "$o" ;;
    *) echo "unknown job $2" >&2; exit 2 ;;
  esac > "$tmp/log" 2>&1 || { echo "$2 failed with $b:" >&2; tail -5 "$tmp/log" >&2; exit 1; }
}
binaries=(new)
[ -n "$base" ] && binaries=(base new)
for rep in $(seq 1 "$repeats"); do
  for j in "${jobs[@]}"; do
    for bn in "${binaries[@]}"; do
      b=$new; [ "$bn" = base ] && b=$base
      t0=$(date +%s.%N); job "$b" "$j"; t1=$(date +%s.%N)
      secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
      echo "$bn,$j,$rep,$secs" >> "$csv"
      echo "$bn $j: $secs s" >&2
    done
  done
done
/usr/bin/python3 - "$csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
v = {}
for r in rows:
    v.setdefault(r["job"], {}).setdefault(r["binary"], {})[r["repeat"]] = float(r["wall_s"])
print("| job | before [s] | after [s] | before / after, paired |")
print("|---|---|---|---|")
for j, d in v.items():
    a = statistics.median(d["new"].values())
    if "base" in d:
        b = statistics.median(d["base"].values())
        r = statistics.median(d["base"][k] / d["new"][k] for k in d["new"])
        print(f"| {j} | {b:.1f} | {a:.1f} | {r:.2f} |")
    else:
        print(f"| {j} | - | {a:.1f} | - |")
PY
echo "results: $csv"
