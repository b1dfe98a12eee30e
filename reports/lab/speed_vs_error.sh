#!/usr/bin/env bash
# Speed against error of the laboratory tests (issue 11): specimen size, loading rate and time
# step of the UCS and Brazilian tests (li2022), of the flexible-membrane biaxial test
# (li2021_sand, sigma_3 = 50 and 300 Pa) and block size, time step and rest criterion of the
# angle of repose (li2021_sand, mu 0.3). One command per setting into OUTDIR/<test>_<setting>/,
# on the same seeds within a test so that the settings are paired. Resumable: a setting with a
# summary.json is skipped. Then: /usr/bin/python3 reports/lab/speed_vs_error.py OUTDIR
#
# Usage: reports/lab/speed_vs_error.sh [OUTDIR] [DEMCAL] [TESTS...]   (TESTS: ucs brazilian
# membrane repose; default all). About 1 h on 2 cores, most of it the repose blocks.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-$root/reports/lab/runs}"
demcal="${2:-$root/build/apps/demcal}"
shift $(( $# > 2 ? 2 : $# ))
tests=("$@")
[[ ${#tests[@]} -gt 0 ]] || tests=(ucs brazilian membrane repose)
rock="$root/data/materials/li2022.toml"
sand="$root/data/materials/li2021_sand.toml"
export OMP_WAIT_POLICY=PASSIVE
mkdir -p "$out"

# run NAME COMMAND MATERIAL ARGS...: one setting, skipped when done.
run() {
  local name=$1 cmd=$2 mat=$3 start
  shift 3
  if [[ -f "$out/$name/summary.json" ]]; then echo "$name: done before, skipped"; return; fi
  echo "$name: demcal $cmd $(basename "$mat") $*"
  start=$(date +%s)
  "$demcal" "$cmd" "$mat" "$@" --no-figures --quiet --out "$out/$name" || echo "$name: exit code $?"
  echo "$name: $(( $(date +%s) - start )) s"
}

for t in "${tests[@]}"; do
  case $t in
    ucs)  # defaults: 4 km x 8 km, 2e-5 /s, dt 0.05 s
      for s in "default|" "r1e-5|--strain-rate 1e-5" "r8e-5|--strain-rate 8e-5" \
               "r3.2e-4|--strain-rate 3.2e-4" "dt0.025|--dt 0.025" \
               "W2800|--width 2800 --height 5600" "W5600|--width 5600 --height 11200"; do
        # shellcheck disable=SC2086
        run "ucs_${s%%|*}" ucs "$rock" --seeds 4 --jobs 2 ${s#*|}
      done ;;
    brazilian)  # defaults: D = 4 km, 8e-5 /s (2e-5 /s before this study), dt 0.05 s
      for s in "default|" "r2e-5|--loading-rate 2e-5" "r1e-5|--loading-rate 1e-5" \
               "r3.2e-4|--loading-rate 3.2e-4" "r2e-5_dt0.025|--loading-rate 2e-5 --dt 0.025" \
               "r2e-5_D2800|--loading-rate 2e-5 --diameter 2800" \
               "r2e-5_D5600|--loading-rate 2e-5 --diameter 5600"; do
        # shellcheck disable=SC2086
        run "brazilian_${s%%|*}" brazilian "$rock" --seeds 4 --jobs 2 ${s#*|}
      done ;;
    membrane)  # defaults (the material's [laboratory]): 1 cm x 2 cm, 0.05 /s, dt 0.4 x critical,
               # membrane ends free (membraneclamped_default: the default with --membrane-ends
               # clamped, run by hand)
      m="--boundary membrane --pressures 0.00005,0.0003 --jobs 2"
      for s in "default|--seeds 2" "r0.0125|--seeds 2 --strain-rate 0.0125" \
               "r0.2|--seeds 2 --strain-rate 0.2" "dt0.2|--seeds 2 --dt 6.6e-6" \
               "W0.5cm|--seeds 2 --width 0.005 --height 0.01" \
               "W2cm|--seeds 1 --width 0.02 --height 0.04"; do
        # shellcheck disable=SC2086
        run "membrane_${s%%|*}" biaxial "$sand" $m ${s#*|}
      done ;;
    repose)  # defaults: 10 cm x 2.5 cm block, dt 0.4 x critical, at rest below 1e-6 for 0.05 s
      for s in "default|--seeds 2" "W3cm|--seeds 3 --width 0.03 --height 0.0075" \
               "W5cm|--seeds 3 --width 0.05 --height 0.0125" \
               "W14cm|--seeds 2 --width 0.14 --height 0.035" "dt0.2|--seeds 2 --dt-safety 0.2" \
               "rest1e-5|--seeds 2 --rest-energy-ratio 1e-5" \
               "rest1e-7|--seeds 2 --rest-energy-ratio 1e-7"; do
        # shellcheck disable=SC2086
        run "repose_${s%%|*}" repose "$sand" --jobs 2 ${s#*|}
      done ;;
    *) echo "unknown test $t (ucs brazilian membrane repose)" >&2; exit 2 ;;
  esac
done
