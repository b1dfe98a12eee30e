#!/usr/bin/env bash
# Issue 11, "the rock paper's envelope, explained": the paper's grains with and without bonds,
# and with the candidate bond models and procedures, at the paper's five pressures, paired on
# the same specimen seeds (1-2), curves kept. One `demcal biaxial` run per variant into
# OUTDIR/<variant>/; resumable (a variant with a summary.json is skipped). The variant
# materials are written from data/materials/li2022.toml into OUTDIR/materials/ (one key
# changed each). Then: /usr/bin/python3 reports/biaxial/envelope_table.py OUTDIR
#
# Usage: reports/biaxial/envelope_runs.sh [OUTDIR] [DEMCAL]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-$root/reports/biaxial/runs/envelope}"
demcal="${2:-$root/build/apps/demcal}"
paper="$root/data/materials/li2022.toml"
# 8e-5 /s: within 0.2 MPa / 0.05 deg of the slowest rate on the same specimens (README section 2);
# dt 0.04 s: bonds made at 80 MPa stiffen the specimen beyond the guard of dt = 0.05 s (1.31 x
# the critical step after the peak).
common="--strain-rate 8e-5 --seeds 2 --dt 0.04"
mkdir -p "$out/materials"

# material NAME SED-SCRIPT: li2022.toml with the [bonds] table edited by SED-SCRIPT.
material() {
  sed -e "s/^name = \"li2022\"/name = \"li2022_$1\"/" -e "$2" "$paper" > "$out/materials/$1.toml"
}
material bonded ''
material unbonded '/^\[bonds\]/,/^\[particles\]/{/^\[bonds\]/!{/^\[particles\]/!d}};/^\[bonds\]/a model = "none"\n'
material coulomb 's/^shear_criterion = "strength"/shear_criterion = "coulomb"/'
material bond_stiffness_x10 's/^youngs_modulus = 2.0e8/youngs_modulus = 2.0e9/;s/^shear_modulus = 2.0e8 /shear_modulus = 2.0e9 /'
material bond_shear_stiffness_x10 's/^shear_modulus = 2.0e8 /shear_modulus = 2.0e9 /'
material bond_normal_stiffness_x10 's/^youngs_modulus = 2.0e8/youngs_modulus = 2.0e9/'
# The intact bond's shear spring in parallel with the contact's (docs/materials.md, shear_spring).
material bond_and_contact 's/^shear_criterion = "strength".*/&\nshear_spring = "bond_and_contact"/'
# The parallel bond with the contact bond's strengths and springs: kn_bar = E_b / L with
# L = 140 m (the mean sum of radii), cement radius r_min, thickness the stress thickness 90 m.
parallel_bonds() {
  cat <<TOML
model = "parallel"
radius_multiplier = 1.0
normal_stiffness = 1.43e6
shear_stiffness = 1.43e6
tensile_strength = 1.0e7
cohesion = 2.0e7
friction_angle_deg = $1
gap_tolerance = 0.0
TOML
}
pb_material() {
  awk -v block="$(parallel_bonds "$2")" '
    /^\[bonds\]/ { print; print block; skip = 1; next }
    /^\[/ { skip = 0 }
    !skip { print }' "$paper" | sed "s/^name = \"li2022\"/name = \"li2022_$1\"/" > "$out/materials/$1.toml"
}
pb_material parallel 0
pb_material parallel_phi16.7 16.7

# --bond-after-confinement also sets the working friction after the confinement (the specimen
# is confined with the preparation's friction 0, biaxial_test.h step 2): with the unbonded
# material it gives the fabric of a frictionless confinement without any bond.
variants=(
  "bonded|bonded|"
  "unbonded|unbonded|"
  "unbonded_compaction_40MPa|unbonded|--compaction 40"
  "bonded_at_sigma3|bonded|--bond-after-confinement"
  "unbonded_frictionless_confinement|unbonded|--bond-after-confinement"
  "coulomb|coulomb|"
  "bond_stiffness_x10|bond_stiffness_x10|"
  "bond_shear_stiffness_x10|bond_shear_stiffness_x10|"
  "bond_normal_stiffness_x10|bond_normal_stiffness_x10|"
  "bond_and_contact|bond_and_contact|"
  "bond_and_contact_at_sigma3|bond_and_contact|--bond-after-confinement"
  "bond_and_contact_wall_friction_0.3|bond_and_contact|--wall-friction 0.3"
  "parallel|parallel|"
  "parallel_phi16.7|parallel_phi16.7|"
  "parallel_at_sigma3|parallel|--bond-after-confinement"
)
for v in "${variants[@]}"; do
  IFS='|' read -r name mat args <<<"$v"
  if [[ -f "$out/$name/summary.json" ]]; then echo "$name: done before, skipped"; continue; fi
  echo "$name: demcal biaxial materials/$mat.toml $common $args"
  start=$(date +%s)
  # shellcheck disable=SC2086
  "$demcal" biaxial "$out/materials/$mat.toml" $common $args --jobs 2 --no-figures --quiet \
    --out "$out/$name" || echo "$name: exit code $? (see $out/$name/summary.json)"
  echo "$name: $(( $(date +%s) - start )) s"
done
