#!/usr/bin/env bash
# Runs the paper's scenes (and the compress and bonded benchmark scenes at 1 and 2 threads,
# and their contact-model variants) with two binaries and compares every output byte for byte
# (summary.json and timing files are skipped, they hold wall-clock times; in the others the
# output paths and the wall_time/seconds fields are blanked before the comparison).
set -u
OLD=${1:?old binary}; NEW=${2:?new binary}; OUT=${3:-/tmp/bitwise}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$OUT"; mkdir -p "$OUT"
export OMP_WAIT_POLICY=PASSIVE
cd "$ROOT"
run() { # name, args...
  local name=$1; shift
  for v in old new; do
    local bin=$OLD; [ $v = new ] && bin=$NEW
    "$bin" "$@" --out "$OUT/$v/$name" > "$OUT/$v/$name.log" 2>&1 || echo "$v $name exit $?"
  done
}
mkdir -p "$OUT/old" "$OUT/new"
run biaxial biaxial data/materials/li2022.toml --pressures 10,80 --max-strain 0.03 --no-figures --jobs 2
run ucs ucs data/materials/li2022.toml --seeds 1 --no-figures
run brazilian brazilian data/materials/li2022.toml --seeds 1 --loading-rate 2e-5 --no-figures
run settle run data/scenes/li2022_settle.toml
run beam run data/scenes/bonded_beam.toml
run compress_1thread run data/bench/compress.toml --threads 1
run compress_2threads run data/bench/compress.toml --threads 2
run bonded_2threads run data/bench/bonded.toml --threads 2
# The contact-model variants of the benchmark scene (scene_variants.sh), 3,000 steps each.
root=$ROOT
source "$ROOT/reports/bench/scene_variants.sh"
variants=(compress_rolling compress_linear compress_dashpot_c compress_norotation bonded_parallel)
trap 'for v in "${variants[@]}"; do rm -f "$ROOT/data/bench/bw_$v.toml"; done' EXIT
for v in "${variants[@]}"; do
  write_bench_variant "$v" "$ROOT/data/bench/bw_$v.toml" 3000
  run "${v}_2threads" run "data/bench/bw_$v.toml" --threads 2
done
run shortening shortening data/shortening/li2022.toml --from ../shared/data/li2022/init5km_xyr.dat --total-shortening 1000
# Output paths and wall-clock fields blanked (JSON "seconds"/"output_dir"/"run_dir" values,
# the wall_time_s column of tests.csv), everything else byte for byte.
normalise() {
  sed -E -e "s#$OUT/(old|new)#OUT#g" -e 's#("(seconds|wall_time_s|output_dir|run_dir)": )[^,}]*#\1X#g' "$1" |
    { case "$1" in *tests.csv) sed -E 's/,[0-9.e+-]+$/,X/' ;; *) cat ;; esac; }
}
fail=0
for f in $(cd "$OUT/old" && find . -type f ! -name '*.log' ! -name 'summary.json' ! -name '*timing*' ! -name '*.png' | sort); do
  if ! cmp -s "$OUT/old/$f" "$OUT/new/$f"; then
    if cmp -s <(normalise "$OUT/old/$f") <(normalise "$OUT/new/$f"); then
      echo "same but for paths and wall times: $f"
    else
      echo "DIFFERENT: $f"; fail=1
    fi
  fi
done
n=$(cd "$OUT/old" && find . -type f ! -name '*.log' ! -name 'summary.json' ! -name '*timing*' ! -name '*.png' | wc -l)
echo "compared $n files; differing: $fail"
