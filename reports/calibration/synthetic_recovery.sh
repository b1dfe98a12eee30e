#!/usr/bin/env bash
# Synthetic-target check (issue 4): targets produced by known micro-parameters, so the answer
# is known. The suite of the material with C and mu set is run once (demcal biaxial, the same
# suite as the campaign's), its c and phi become the targets (tolerances 0.1 MPa, 0.1 deg), and
# compare_methods.sh searches them from the paper's start; synthetic.md says how close each
# method gets to the known C and mu.
#
#   reports/calibration/synthetic_recovery.sh OUT_DIR C_PA MU [BUDGET] [--quick] [METHODS...]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
demcal=${DEMCAL:-$root/build/apps/demcal}
out=${1:?usage: synthetic_recovery.sh OUT_DIR C_PA MU [BUDGET] [--quick] [METHODS...]}
c_true=${2:?C [Pa]}
mu_true=${3:?mu [-]}
shift 3
budget=30
if [[ ${1:-} =~ ^[0-9]+$ ]]; then budget=$1; shift; fi
quick=""; size=()
if [ "${1:-}" = --quick ]; then quick=--quick; size=(--width 4000 --height 8000); shift; fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
sed -e "s/^shear_strength = .*/shear_strength = $c_true/" -e "s/^friction = .*/friction = $mu_true/" \
  "$root/data/materials/li2022.toml" > "$out/truth_material.toml"
"$demcal" biaxial "$out/truth_material.toml" --profile fast "${size[@]}" --seed 1 --no-figures --quiet --out "$out/truth" >&2
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
env = json.load(open(os.path.join(out, "truth", "summary.json")))["envelope"]
with open(os.path.join(out, "targets.toml"), "w") as f:
    f.write('name = "synthetic"\n[[target]]\nobservable = "cohesion"\nvalue = %r\ntolerance = 1.0e5\n'
            '[[target]]\nobservable = "friction_angle_deg"\nvalue = %r\ntolerance = 0.1\n'
            % (env["cohesion"], env["friction_angle_deg"]))
print("synthetic targets: c = %.4f MPa, phi = %.4f deg" % (env["cohesion"] / 1e6, env["friction_angle_deg"]))
PY
rel=$(/usr/bin/python3 -c "import os,sys; print(os.path.relpath(sys.argv[1], sys.argv[2]))" "$root/data/materials/li2022.toml" "$out")
sed -e "s|^material = .*|material = \"$rel\"|" -e "s|^targets = .*|targets = \"targets.toml\"|" -e 's|^name = "li2022"|name = "synthetic"|' \
  "$root/data/calibrations/li2022.toml" > "$out/synthetic.toml"
"$root/reports/calibration/compare_methods.sh" "$out/methods" "$budget" $quick --config "$out/synthetic.toml" "$@"
/usr/bin/python3 - "$out" "$c_true" "$mu_true" "$@" <<'PY'
import json, math, os, sys
out, c_true, mu_true = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
methods = sys.argv[4:] or ["surrogate", "ceres_lm", "ceres_dogleg", "bobyqa", "neldermead", "cobyla", "direct_l", "crs2"]
lines = ["| method | status | simulations | C found [MPa] | C error [%] | mu found | mu error |",
         "|---|---|---|---|---|---|---|"]
for m in methods:
    p = os.path.join(out, "methods", m, "summary.json")
    if not os.path.exists(p):
        continue
    s = json.load(open(p))
    par = {q["name"]: q["calibrated"] for q in s["parameters"]}
    c, mu = par["bonds.shear_strength"], par["contact.friction"]
    lines.append("| %s | %s | %d | %.3f | %+.1f | %.4f | %+.4f |" % (m, s["status"], s["simulations"], c / 1e6,
                 100 * (c / c_true - 1), mu, mu - mu_true))
text = "known: C = %.4g MPa, mu = %.4g\n\n" % (c_true / 1e6, mu_true) + "\n".join(lines) + "\n"
open(os.path.join(out, "synthetic.md"), "w").write(text)
print(text)
PY
