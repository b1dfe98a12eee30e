#!/usr/bin/env python3
"""The companion sand paper's biaxial table beside ours, and the variants' envelopes.

Reads reports/sand/runs/<name>/summary.json (written by `demcal biaxial`, see
reports/sand/run_biaxial.sh) and prints Markdown tables: peak deviators per pressure (mean and
spread over the seeds of a run) against Li et al. 2021 (Fig. 4: 350.9, 475.5, 728.5, 920.2 Pa
at sigma_3 = 50, 100, 200, 300 Pa; phi 32.3 deg, c 67.4 Pa), and the envelope of every run.
With --figure FILE also draws the Mohr-Coulomb lines (sigma_1 against sigma_3) of the paper
and of the runs (matplotlib).

Usage: reports/sand/biaxial_table.py [--runs DIR] [--figure FILE]
"""
import argparse
import json
import math
import pathlib
import statistics
import sys

PAPER = {50.0: 350.9, 100.0: 475.5, 200.0: 728.5, 300.0: 920.2}  # sigma_3 [Pa] -> peak q [Pa]
PAPER_PHI, PAPER_C = 32.3, 67.4
PAPER_STRAIN = {50.0: 0.16, 100.0: 0.11, 200.0: 0.11, 300.0: 0.14}


def load(run_dir):
    s = json.loads((run_dir / "summary.json").read_text())
    peaks, strains = {}, {}
    for t in s["tests"]:
        if t.get("termination") != "converged":
            continue
        p = round(float(t["confining_pressure"]), 6)
        peaks.setdefault(p, []).append(float(t["peak_deviator"]))
        strains.setdefault(p, []).append(float(t["axial_strain_at_peak"]))
    return s, peaks, strains


def mean_sd(v):
    if not v:
        return float("nan"), float("nan")
    return statistics.fmean(v), (statistics.stdev(v) if len(v) > 1 else 0.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default=str(pathlib.Path(__file__).parent / "runs"))
    ap.add_argument("--figure")
    a = ap.parse_args()
    # Biaxial suites only (the repose runs share the folder; their summaries have no "tests").
    runs = sorted(p for p in pathlib.Path(a.runs).iterdir()
                  if (p / "summary.json").exists() and "tests" in json.loads((p / "summary.json").read_text()))
    if not runs:
        sys.exit(f"error: no biaxial run with a summary.json in {a.runs}")
    data = {r.name: load(r) for r in runs}

    main_run = "membrane" if "membrane" in data else runs[0].name
    s, peaks, strains = data[main_run]
    print(f"Peaks of run `{main_run}` ({len(s['seeds'])} seed(s)) against the paper:\n")
    print("| sigma_3 [Pa] | paper peak q [Pa] | ours [Pa] (mean +- sd) | ours / paper | eps_a at peak, paper | ours |")
    print("|---|---|---|---|---|---|")
    for p, q in PAPER.items():
        m, sd = mean_sd(peaks.get(p, []))
        e, _ = mean_sd(strains.get(p, []))
        print(f"| {p:g} | {q:g} | {m:.1f} +- {sd:.1f} | {m / q:.2f} | {PAPER_STRAIN[p]:.2f} | {e:.3f} |")
    print("\nEnvelopes (peak, pooled over seeds and pressures; sigma_1 on sigma_3 fit):\n")
    print("| run | seeds | converged | phi [deg] | c [Pa] | R^2 | peak q at 50 / 300 Pa [Pa] | worst servo [%] | seconds per test |")
    print("|---|---|---|---|---|---|---|---|---|")
    print(f"| paper (Li et al. 2021) | | | {PAPER_PHI} | {PAPER_C} | | {PAPER[50.0]} / {PAPER[300.0]} | | |")
    for name, (s, peaks, _) in data.items():
        e = s["envelope"]
        tests = s["tests"]
        ok = sum(1 for t in tests if t.get("termination") == "converged")
        worst = max((float(t["worst_servo_deviation"]) for t in tests
                     if t.get("termination") == "converged"), default=float("nan"))
        secs = statistics.median(float(t["wall_time_s"]) for t in tests)
        lo, _ = mean_sd(peaks.get(50.0, []))
        hi, _ = mean_sd(peaks.get(300.0, []))
        phi = e.get("friction_angle_deg", float("nan")) if e.get("status") == "success" else float("nan")
        c = e.get("cohesion", float("nan")) if e.get("status") == "success" else float("nan")
        r2 = e.get("r_squared")
        r2 = float("nan") if r2 is None or e.get("status") != "success" else r2
        print(f"| {name} | {len(s['seeds'])} | {ok}/{len(tests)} | {phi:.1f} | {c:.1f} | {r2:.4f} | "
              f"{lo:.0f} / {hi:.0f} | {100 * worst:.2f} | {secs:.0f} |")

    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4.5))
        x = [0.0, 320.0]
        k = (1 + math.sin(math.radians(PAPER_PHI))) / (1 - math.sin(math.radians(PAPER_PHI)))
        ax.plot(list(PAPER), [p + q for p, q in PAPER.items()], "ks", label="paper peaks")
        ax.plot(x, [2 * PAPER_C * math.sqrt(k) + k * v for v in x], "k-", lw=1,
                label=f"paper: phi {PAPER_PHI}, c {PAPER_C} Pa")
        for name, (s, peaks, _) in data.items():
            e = s["envelope"]
            if e.get("status") != "success":
                continue
            pts = sorted((p, p + q) for p, qs in peaks.items() for q in qs)
            line, = ax.plot([p for p, _ in pts], [v for _, v in pts], "o", ms=3)
            ax.plot(x, [e["intercept"] + e["slope"] * v for v in x], "-", lw=1, color=line.get_color(),
                    label=f"{name}: phi {e['friction_angle_deg']:.1f}, c {e['cohesion']:.0f} Pa")
        ax.set_xlabel("sigma_3 [Pa]")
        ax.set_ylabel("sigma_1 at the peak [Pa]")
        ax.set_title("Companion sand paper, flexible-membrane biaxial")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=130)


if __name__ == "__main__":
    main()
