#!/usr/bin/env bash
# Reproducing the paper's biaxial table (issue 3): the paper's micro-parameters at its five
# pressures under the unknown parts of its procedure (li2022-model.md section 7: specimen
# size, preparation, loading rate, boundary), one `demcal biaxial` run per variant into
# OUTDIR/<variant>/, on the same specimen seeds so that the variants are paired. Resumable
# like speed_vs_error.sh. Then: /usr/bin/python3 reports/biaxial/paper_table.py OUTDIR
#
# Usage: reports/biaxial/paper_variants.sh [OUTDIR] [DEMCAL]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-$root/reports/biaxial/runs/paper_variants}"
demcal="${2:-$root/build/apps/demcal}"
material="$root/data/materials/li2022.toml"
# Loading rate of the variants: 8e-5 /s, within 0.3 MPa / 0.3 deg of the slowest rate on the
# same specimens (speed_vs_error.md), four times cheaper than the default 2e-5.
common="--strain-rate 8e-5 --seeds 2"
mkdir -p "$out"

variants=(
  "baseline|"
  "compaction_10MPa|--compaction 10"
  "compaction_40MPa|--compaction 40"
  "bond_at_sigma3|--bond-after-confinement"
  "wall_friction_0.3|--wall-friction 0.3"
  "bond_at_sigma3_compaction_10MPa|--bond-after-confinement --compaction 10"
  "bond_at_sigma3_wall_friction_0.3|--bond-after-confinement --wall-friction 0.3"
  "bond_at_sigma3_W5600|--bond-after-confinement --width 5600 --height 11200"
  "W5600|--width 5600 --height 11200"
)
with_common=()
for v in "${variants[@]}"; do with_common+=("${v%%|*}|$common ${v#*|}"); done
# shellcheck source=run_settings.sh
source "$here/run_settings.sh"
run_settings "${with_common[@]}"
