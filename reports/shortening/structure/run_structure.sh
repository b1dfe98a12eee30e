#!/usr/bin/env bash
# The structure study's runs (README.md here): each variant of the paper's case as an ensemble of
# the paper's initial model and last-bit perturbations of it, 20 km each, one member at a time
# on both cores. Resumable: a variant whose ensemble holds MEMBERS members is skipped, a member
# already finished is kept and one cut short resumes from its checkpoint (demcal shortening
# --perturbations does both).
#
#   reports/shortening/structure/run_structure.sh OUT [VARIANT ...]    (default: every variant)
#
# Environment: DEMCAL (default build/apps/demcal), MEMBERS (default 3; a larger count later adds
# members to a finished variant), SHARED (../shared).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
out="${1:?usage: run_structure.sh OUT [VARIANT ...]}"
shift
demcal="${DEMCAL:-$root/build/apps/demcal}"
members="${MEMBERS:-3}"
shared="${SHARED:-$root/../shared}"
init="$shared/data/li2022/init5km_xyr.dat"
[[ -f "$init" ]] || { echo "run_structure.sh: $init is missing (the paper's initial model)" >&2; exit 2; }
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"

v="$here/variants"
mat="$root/reports/shortening/variants"
# name | sandbox file | extra arguments (a --material for the material variants) | members (when
# not MEMBERS: the two runs at dt 0.025 s cost twice as much); the singles first, then the pairs
# (A+B)
table() {
  cat <<T
walls_old_formula|$v/sandbox_base.toml|
wall_counts|$v/sandbox_wall_counts.toml|
viscous|$v/sandbox_viscous.toml|
crush|$v/sandbox_base.toml|--material $v/li2022_crush.toml
crush_calibrated|$v/sandbox_base.toml|--material $v/li2022_crush_calibrated.toml
crush100|$v/sandbox_base.toml|--material $v/li2022_crush100.toml
calibrated|$v/sandbox_base.toml|--material $root/reports/calibration/runs/mission_full/calibrated_material.toml
coulomb_calibrated|$v/sandbox_base.toml|--material $root/reports/shortening/runs/variant_coulomb_calibrated/calibrated_material.toml
bonding_distance|$v/sandbox_base.toml|--material $mat/li2022_bonding_distance.toml
local02|$v/sandbox_local02.toml|
dt0025|$v/sandbox_dt0025.toml||1
viscous_dt0025|$v/sandbox_viscous_dt0025.toml||1
crush_calibrated+bonding_distance|$v/sandbox_base.toml|--material $v/li2022_crush_calibrated_bonding_distance.toml
crush_calibrated+local02|$v/sandbox_local02.toml|--material $v/li2022_crush_calibrated.toml
crush_calibrated+wall_counts|$v/sandbox_wall_counts.toml|--material $v/li2022_crush_calibrated.toml
local02+dt0025|$v/sandbox_local02_dt0025.toml||1
T
}

want=("$@")
table | while IFS='|' read -r name config extra count; do
  if ((${#want[@]})); then
    keep=0
    for w in "${want[@]}"; do [[ "$w" == "$name" ]] && keep=1; done
    ((keep)) || continue
  fi
  dest="$out/$name"
  n="${count:-$members}"
  if [[ -f "$dest/ensemble/ensemble_members.csv" ]] &&
     (( $(wc -l < "$dest/ensemble/ensemble_members.csv") > n )); then
    echo "$name: done"
    continue
  fi
  if [[ -f "$out/$name.log" ]] && grep -q "no member finished" "$out/$name.log"; then
    echo "$name: every member went unstable before (see $out/$name.log)"
    continue
  fi
  if [[ "$extra" == --material* && ! -f "${extra#--material }" ]]; then
    echo "$name: skipped (${extra#--material } does not exist yet)"
    continue
  fi
  bin="$demcal"
  # The wall-row formula of 6626050 (before a87615c) exists only as a scratch binary.
  if [[ "$name" == walls_old_formula ]]; then
    bin="${DEMCAL_OLD_ROWS:-}"
    [[ -x "$bin" ]] || { echo "$name: skipped (DEMCAL_OLD_ROWS not set)"; continue; }
  fi
  echo "$name: $(date -u +%H:%M:%S) start"
  start=$(date +%s)
  # shellcheck disable=SC2086
  "$bin" shortening "$config" --from "$init" --perturbations "$n" --jobs 1 --threads 2 \
      --no-figures --quiet --out "$dest" $extra > "$out/$name.log" 2>&1 ||
    { echo "$name: FAILED (see $out/$name.log)"; continue; }
  echo "$name: $(( $(date +%s) - start )) s"
done
