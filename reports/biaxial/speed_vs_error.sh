#!/usr/bin/env bash
# Speed against error of the biaxial suite (issue 3): the paper's material at the paper's five
# pressures, varying specimen size, loading rate, time step and seed, one `demcal biaxial` run
# per setting into OUTDIR/<setting>/. Resumable: a setting whose summary.json exists is
# skipped (summary.json is written last and atomically), so rerun the same command after an
# interruption. Then: /usr/bin/python3 reports/biaxial/speed_vs_error.py OUTDIR
#
# Usage: reports/biaxial/speed_vs_error.sh [OUTDIR] [DEMCAL]
#   OUTDIR default reports/biaxial/runs/speed_vs_error; DEMCAL default build/apps/demcal.
# Cost on 2 cores: about 30 min (the reference, the largest and slowest setting, is a third).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-$root/reports/biaxial/runs/speed_vs_error}"
demcal="${2:-$root/build/apps/demcal}"
material="$root/data/materials/li2022.toml"
mkdir -p "$out"

# name | extra arguments. Specimen W x 2W; rates in 1/s; dt in s. Seeds 1-4 where the seed
# spread is measured (sizes), 1-2 elsewhere (the same specimens, so differences are paired).
settings=(
  "W4000_r2e-5_dt0.05|--width 4000 --height 8000 --strain-rate 2e-5 --seeds 4"
  "W4000_r8e-5_dt0.05|--width 4000 --height 8000 --strain-rate 8e-5 --seeds 2"
  "W4000_r1.6e-4_dt0.05|--width 4000 --height 8000 --strain-rate 1.6e-4 --seeds 2"
  "W4000_r4e-5_dt0.05|--width 4000 --height 8000 --strain-rate 4e-5 --seeds 2"
  "W4000_r1e-5_dt0.05|--width 4000 --height 8000 --strain-rate 1e-5 --seeds 2"
  "W2000_r2e-5_dt0.05|--width 2000 --height 4000 --strain-rate 2e-5 --seeds 4"
  "W2800_r2e-5_dt0.05|--width 2800 --height 5600 --strain-rate 2e-5 --seeds 4"
  "W5600_r2e-5_dt0.05|--width 5600 --height 11200 --strain-rate 2e-5 --seeds 4"
  "W4000_r2e-5_dt0.025|--width 4000 --height 8000 --strain-rate 2e-5 --dt 0.025 --seeds 2"
  "W4000_r2e-5_dt0.075|--width 4000 --height 8000 --strain-rate 2e-5 --dt 0.075 --seeds 2"
  "W5600_r1e-5_dt0.05|--width 5600 --height 11200 --strain-rate 1e-5 --seeds 2"
)
# shellcheck source=run_settings.sh
source "$here/run_settings.sh"
run_settings "${settings[@]}"
