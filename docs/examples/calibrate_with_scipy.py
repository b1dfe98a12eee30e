#!/usr/bin/env python3
"""A calibration driven by scipy instead of demcal's own methods (docs/python.md).

scipy.optimize.least_squares moves the micro-parameters of a campaign (default: the mission
case, data/calibrations/li2022.toml with its quick preset: the bond shear strength and the
particle friction, for cohesion 10.5 MPa and friction angle 18.6 deg) and demcal.Objective
runs the campaign's biaxial suite at each point. Every evaluation goes to OUT/evaluations.csv
(the campaign's log format), so a second run with the same OUT takes the points it already
knows from the log instead of simulating them again.

    PYTHONPATH=build/python python3 docs/examples/calibrate_with_scipy.py [--campaign FILE]
        [--full] [--max-nfev N] [--out DIR]

Each evaluation is one suite, about 8 s on 2 cores with the quick preset. The residuals are
demcal's (weight x (observed - target) / tolerance), so |r| < 1 is a hit. The suite of one
specimen is noisy at the 0.1-0.2 MPa level between neighbouring points, so the finite
differences use steps of 5 % of each parameter (diff_step), not scipy's default 1e-8.
--max-nfev is scipy's max_nfev: evaluations of the residuals, not counting the finite
differences, so each costs 1 + (number of parameters) suites. CI runs it with --max-nfev 1
(three suites: the start and its two finite differences). From the start of the mission
case, --max-nfev 3 (nine suites, 74 s) went from objective 2715 to 3.0 (c 10.46 MPa,
phi 18.43 deg at C = 23.3 MPa, mu = 0.556).
"""
import argparse
import pathlib
import time

import numpy as np
import scipy.optimize

import demcal

root = pathlib.Path(__file__).resolve().parents[2]
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--campaign", default=str(root / "data/calibrations/li2022.toml"))
parser.add_argument("--full", action="store_true", help="the campaign's full preset, not [quick]")
parser.add_argument("--max-nfev", type=int, default=10)
parser.add_argument("--out", default="out/calibrate_with_scipy")
args = parser.parse_args()

out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
f = demcal.Objective(args.campaign, quick=not args.full, log=out / "evaluations.csv")
names = [p["name"] for p in f.parameters]
units = [p["unit"] for p in f.parameters]
print("parameters:", ", ".join(f"{n} [{u}]" for n, u in zip(names, units)))
print("targets:", ", ".join(f"{t['observable']} = {t['value']:g} +- {t['tolerance']:g} [{t['unit']}]"
                            for t in f.targets))
best = {"objective": np.inf}


def residuals(x):
    t0 = time.perf_counter()
    e = f(x)
    seen = "from the log" if e["from_log"] else f"{time.perf_counter() - t0:.1f} s"
    obs = ", ".join(f"{k} {v:.5g}" for k, v in e["observables"].items())
    print(f"  {', '.join(f'{v:.5g}' for v in x)} -> {obs}; objective {e['objective']:.4g} ({seen})",
          flush=True)
    if e["status"] != "ok":
        # A failed suite: a large residual steers the search away from it.
        return np.full(len(f.targets), 1e3)
    if e["objective"] < best["objective"]:
        best.update(e)
    return e["residuals"]


lower, upper = f.bounds
fit = scipy.optimize.least_squares(residuals, f.start, bounds=(lower, upper), diff_step=0.05,
                                   x_scale=f.start, max_nfev=args.max_nfev)
print(f"scipy: {fit.message} ({fit.nfev} evaluations of the residuals)")
print("best point:", ", ".join(f"{n} = {v:.5g} {u}" for n, v, u in zip(names, best["parameters"], units)))
print("its observables:", ", ".join(f"{k} = {v:.5g}" for k, v in best["observables"].items()),
      "; residuals", np.round(best["residuals"], 3), "; hit" if np.all(np.abs(best["residuals"]) < 1) else "")
print(f"log: {out / 'evaluations.csv'}")
