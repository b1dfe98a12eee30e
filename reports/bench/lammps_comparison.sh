#!/usr/bin/env bash
# Speed comparison of demcal with LAMMPS on the standard 2D workload of ../shared/bench/lammps.
#
#   reports/bench/lammps_comparison.sh [REPEATS]      (default 3; run from anywhere)
#
# For each variant (settle, compress) and each thread count (1, 2) it runs LAMMPS
# (../shared/bench/lammps/run.sh, MPI ranks) and demcal (data/bench/<variant>.toml, OpenMP
# threads) one after the other, REPEATS times, and prints particle-steps per second (psps) of
# the time-stepping loop of each (LAMMPS: its "Loop time"; demcal: summary.json's
# particle_steps_per_second, stepping only) with medians and the ratio demcal / LAMMPS.
# The model variants (data/bench/bonded.toml, every contact of the dense pile bonded; the same
# with parallel bonds; the compress pile with rolling resistance) are compared with demcal's
# own unbonded compress speed, at 1 and 2 threads. Results also go to
# reports/bench/runs/<date>/bench.csv. Needs: build/apps/demcal, and
#   apt-get install -y lammps openmpi-bin
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
shared=${DEMCAL_SHARED_DIR:-$root/../shared}
lammps_dir=$shared/bench/lammps
demcal=${DEMCAL:-$root/build/apps/demcal}
repeats=${1:-3}
command -v lmp >/dev/null || { echo "lmp not found: apt-get install -y lammps openmpi-bin" >&2; exit 2; }
[ -x "$demcal" ] || { echo "$demcal not found: build demcal first" >&2; exit 2; }
[ -d "$lammps_dir" ] || { echo "$lammps_dir missing (the shared benchmark inputs)" >&2; exit 2; }
out=$root/reports/bench/runs/$(date +%Y-%m-%d_%H%M%S)
mkdir -p "$out"
csv=$out/bench.csv
echo "code,variant,threads,repeat,particle_steps_per_second" > "$csv"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# Feature variants of the compress scene (without rotation, dashpot, both) and the model
# variants (rolling resistance; the bonded pile with parallel bonds), written next to the
# originals so that relative paths still work (scene_variants.sh says what each changes).
. "$root/reports/bench/scene_variants.sh"
for v in compress_norotation compress_nodashpot compress_bare compress_rolling bonded_parallel; do
  write_bench_variant "$v" "$root/data/bench/$v.toml"
done
trap 'rm -rf "$tmp" "$root"/data/bench/compress_{norotation,nodashpot,bare,rolling}.toml "$root"/data/bench/bonded_parallel.toml' EXIT

run_demcal() {  # variant threads -> psps
  "$demcal" run "$root/data/bench/$1.toml" --threads "$2" --quiet --out "$tmp/$1_$2" >/dev/null
  /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['particle_steps_per_second'])" "$tmp/$1_$2/summary.json"
}
run_lammps() {  # variant ranks -> psps
  "$lammps_dir/run.sh" "$1" "$2" | sed -n 's/.*psps=\([0-9.e+-]*\).*/\1/p'
}

for rep in $(seq 1 "$repeats"); do
  for variant in settle compress; do
    for th in 1 2; do
      echo "lammps,$variant,$th,$rep,$(run_lammps $variant $th)" >> "$csv"
      echo "demcal,$variant,$th,$rep,$(run_demcal $variant $th)" >> "$csv"
    done
  done
  for th in 1 2; do
    for v in bonded bonded_parallel compress_rolling; do
      echo "demcal,$v,$th,$rep,$(run_demcal $v $th)" >> "$csv"
    done
  done
  # Model only what a scene needs: the same dense workload without rotation, without the
  # contact dashpot, and without both, at 1 thread.
  for f in norotation nodashpot bare; do echo "demcal,compress_$f,1,$rep,$(run_demcal compress_$f 1)" >> "$csv"; done
  echo "repeat $rep of $repeats done" >&2
done

/usr/bin/python3 "$root/reports/bench/summarize.py" "$csv"
