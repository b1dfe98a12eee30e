#!/usr/bin/python3
"""Speed against error of the biaxial suite: table and figure from speed_vs_error.sh's runs.

Usage: /usr/bin/python3 reports/biaxial/speed_vs_error.py OUTDIR [--reference NAME] [--stop F ...]

Reads OUTDIR/<setting>/summary.json (demcal biaxial, calibration/suite_report.h), where the
setting's name is W<width m>_r<strain rate 1/s>_dt<time step s>. For every setting:

  cost      particle-steps of one test and of one five-pressure suite (particles x
            (confinement + loading steps): machine-independent), that in seconds at --psps
            (one quiet core), and the measured median wall time of one test;
  c, phi    per seed (its own five-pressure envelope), their mean and sample standard
            deviation over the seeds, and the pooled envelope over all seeds;
  error     against the reference setting (default: the largest, slowest one, W5600_r1e-5):
            |mean c - c_ref| and |mean phi - phi_ref| over the seeds both ran (paired: the
            same seeds) and, for the W4000 settings, paired against W4000 at the slowest rate.

--stop F emulates the post-peak stop (stop once the deviator has fallen below F x peak after
the peak) on the recorded curves: the curve rows are the same window means the test uses, and
the run up to the stop is the same run, so the peak such a run would find and the fraction of
its loading steps are exact, not estimated.

Writes OUTDIR/speed_vs_error.csv (units in the header), OUTDIR/speed_vs_error.md (the table)
and OUTDIR/speed_vs_error.png (time per suite against error in c and phi).
"""
import argparse
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PRESSURE_FIT_MIN = 2


def fit(sigma3, sigma1):
    """sigma1 = a + b sigma3 by least squares -> (c [same unit], phi [deg])."""
    n = len(sigma3)
    if n < PRESSURE_FIT_MIN:
        return math.nan, math.nan
    mx = sum(sigma3) / n
    my = sum(sigma1) / n
    sxx = sum((x - mx) ** 2 for x in sigma3)
    sxy = sum((x - mx) * (y - my) for x, y in zip(sigma3, sigma1))
    b = sxy / sxx
    a = my - b * mx
    if b <= 1.0:
        return math.nan, math.nan
    phi = math.asin((b - 1.0) / (b + 1.0))
    return a * (1.0 - math.sin(phi)) / (2.0 * math.cos(phi)), math.degrees(phi)


def read_curve(path):
    """The (axial_strain, deviator, step) columns of a curve CSV."""
    with open(path) as f:
        lines = [ln for ln in f if not ln.startswith("#") and ln.strip()]
    rows = list(csv.DictReader(lines))
    return [(float(r["axial_strain[-]"]), float(r["deviator[Pa]"]), int(r["step[-]"])) for r in rows]


def emulate_stop(curve, fraction, min_strain=0.005):
    """Peak deviator and the fraction of loading steps of a run stopped at `fraction` x peak,
    at least `min_strain` beyond the strain at the peak (BiaxialOptions::post_peak_min_strain)."""
    peak, strain_at_peak = -math.inf, 0.0
    for strain, q, step in curve:
        if q > peak:
            peak, strain_at_peak = q, strain
        elif peak > 0 and strain >= strain_at_peak + min_strain and q < fraction * peak:
            return peak, step / curve[-1][2]
    return peak, 1.0


class Setting:
    def __init__(self, name, folder, stop=None):
        m = re.fullmatch(r"W([0-9.]+)_r([0-9.e+-]+)_dt([0-9.]+)", name)
        if not m:
            raise ValueError(f"{folder}: setting name '{name}' is not W<width>_r<rate>_dt<dt>")
        self.name = name + (f"_stop{stop:g}" if stop else "")
        self.base = name
        self.width, self.rate, self.dt = float(m.group(1)), float(m.group(2)), float(m.group(3))
        self.stop = stop
        path = os.path.join(folder, "summary.json")
        with open(path) as f:
            s = json.load(f)
        self.finished = bool(s.get("all_finished"))
        self.status = s.get("status")
        tests = s["tests"]
        self.seeds = sorted({t["seed"] for t in tests})
        self.particles = max(t["particles"] for t in tests)
        self.converged = sum(t["termination"] == "converged" for t in tests)
        self.tests = len(tests)
        times, steps = [], []
        by_seed = {}
        for t in tests:
            peak = t["peak_deviator"]
            conf, load = t["confinement_steps"], t["loading_steps"]
            share = 1.0
            if stop and t["termination"] == "converged":
                peak, share = emulate_stop(read_curve(os.path.join(folder, t["curve"])), stop)
            wall = t["wall_time_s"]
            # Cost of the stopped run: the confinement and `share` of the loading; the wall
            # time is split in proportion to the steps.
            total_steps = conf + load
            run_steps = conf + share * load
            times.append(wall * run_steps / total_steps if total_steps else wall)
            steps.append(t["particles"] * run_steps)
            if t["termination"] == "converged" and peak is not None:
                by_seed.setdefault(t["seed"], []).append((t["confining_pressure"], peak))
        self.test_time = sorted(times)[len(times) // 2]
        self.suite_time = sum(times) / max(1, len(self.seeds))
        self.particle_steps = sorted(steps)[len(steps) // 2]
        self.suite_particle_steps = sum(steps) / max(1, len(self.seeds))
        self.c, self.phi = {}, {}
        for seed, pts in by_seed.items():
            c, phi = fit([p for p, _ in pts], [p + q for p, q in pts])
            if math.isfinite(c):
                self.c[seed], self.phi[seed] = c * 1e-6, phi

    def mean(self, which, seeds=None):
        d = self.c if which == "c" else self.phi
        vals = [d[s] for s in (seeds if seeds is not None else d) if s in d]
        return sum(vals) / len(vals) if vals else math.nan

    def std(self, which):
        d = self.c if which == "c" else self.phi
        vals = list(d.values())
        if len(vals) < 2:
            return math.nan
        m = sum(vals) / len(vals)
        return math.sqrt(sum((v - m) ** 2 for v in vals) / (len(vals) - 1))


def paired_error(s, ref, which):
    common = sorted(set(s.c) & set(ref.c))
    if not common:
        return math.nan
    return abs(s.mean(which, common) - ref.mean(which, common))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("outdir")
    ap.add_argument("--reference", default="W5600_r1e-5_dt0.05")
    ap.add_argument("--psps", type=float, default=1.8e7,
                    help="particle-steps per second of one test on one quiet core, to turn the "
                         "machine-independent cost into seconds (default 1.8e7, measured)")
    ap.add_argument("--stop", type=float, action="append", default=[],
                    help="emulate a post-peak stop at this fraction of the peak (repeatable)")
    args = ap.parse_args()
    settings = []
    for name in sorted(os.listdir(args.outdir)):
        folder = os.path.join(args.outdir, name)
        if not os.path.isfile(os.path.join(folder, "summary.json")):
            continue
        try:
            settings.append(Setting(name, folder))
            for f in args.stop:
                settings.append(Setting(name, folder, f))
        except (ValueError, KeyError, OSError) as e:
            print(f"speed_vs_error: error: {e}", file=sys.stderr)
            return 2
    if not settings:
        print(f"speed_vs_error: error: no settings with a summary.json in {args.outdir}", file=sys.stderr)
        return 2
    ref = next((s for s in settings if s.name == args.reference), None)
    if ref is None:
        print(f"speed_vs_error: warning: reference {args.reference} not run yet; errors are NaN",
              file=sys.stderr)
    w4000_slow = [s for s in settings if s.width == 4000 and s.dt == 0.05 and not s.stop]
    w4000_ref = min(w4000_slow, key=lambda s: s.rate) if w4000_slow else None

    rows = []
    for s in sorted(settings, key=lambda s: (s.width, -s.rate, s.dt, s.stop or 0)):
        rows.append({
            "setting": s.name, "particles": s.particles, "seeds": len(s.seeds),
            "converged": f"{s.converged}/{s.tests}",
            "test_time_s": s.test_time, "suite_time_s": s.suite_time,
            "particle_steps": s.particle_steps,
            "suite_particle_steps": s.suite_particle_steps,
            "suite_time_quiet_s": s.suite_particle_steps / args.psps,
            "c_mean_MPa": s.mean("c"), "c_std_MPa": s.std("c"),
            "phi_mean_deg": s.mean("phi"), "phi_std_deg": s.std("phi"),
            "err_c_ref_MPa": paired_error(s, ref, "c") if ref else math.nan,
            "err_phi_ref_deg": paired_error(s, ref, "phi") if ref else math.nan,
            "err_c_w4000_MPa": paired_error(s, w4000_ref, "c") if (w4000_ref and s.width == 4000) else math.nan,
            "err_phi_w4000_deg": paired_error(s, w4000_ref, "phi") if (w4000_ref and s.width == 4000) else math.nan,
            "per_seed": "; ".join(f"{k}: {s.c[k]:.2f}/{s.phi[k]:.2f}" for k in sorted(s.c)),
        })
    units = {"test_time_s": "s", "suite_time_s": "s", "particle_steps": "-", "suite_particle_steps": "-",
             "suite_time_quiet_s": "s", "c_mean_MPa": "MPa",
             "c_std_MPa": "MPa", "phi_mean_deg": "deg", "phi_std_deg": "deg", "err_c_ref_MPa": "MPa",
             "err_phi_ref_deg": "deg", "err_c_w4000_MPa": "MPa", "err_phi_w4000_deg": "deg"}
    csv_path = os.path.join(args.outdir, "speed_vs_error.csv")
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([f"{k}[{units[k]}]" if k in units else k for k in rows[0]])
        for r in rows:
            w.writerow([f"{v:.6g}" if isinstance(v, float) else v for v in r.values()])

    def fmt(v, d=2):
        return "-" if isinstance(v, float) and not math.isfinite(v) else f"{v:.{d}f}"

    md = [f"Reference: {args.reference} (errors: same seeds). W4000 column: paired against "
          f"{w4000_ref.name if w4000_ref else '-'}.", "",
          f"Cost: particle-steps of one five-pressure suite (one seed), and that at {args.psps:.3g} "
          "particle-steps/s (one quiet core); 's / test' is the measured median (a loaded machine).", "",
          "| setting | particles | seeds | s / test measured | suite [particle-steps] | s / suite (quiet core) | c mean (std) MPa | "
          "phi mean (std) deg | dc ref | dphi ref | dc W4000 | dphi W4000 | per seed c/phi |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['setting']} | {r['particles']} | {r['seeds']} | {fmt(r['test_time_s'], 1)} | "
                  f"{r['suite_particle_steps']:.3g} | {fmt(r['suite_time_quiet_s'], 0)} | {fmt(r['c_mean_MPa'])} ({fmt(r['c_std_MPa'])}) | "
                  f"{fmt(r['phi_mean_deg'])} ({fmt(r['phi_std_deg'])}) | {fmt(r['err_c_ref_MPa'])} | "
                  f"{fmt(r['err_phi_ref_deg'])} | {fmt(r['err_c_w4000_MPa'])} | "
                  f"{fmt(r['err_phi_w4000_deg'])} | {r['per_seed']} |")
    md_path = os.path.join(args.outdir, "speed_vs_error.md")
    with open(md_path, "w") as f:
        f.write("\n".join(md) + "\n")

    # Figure: one point per setting (full runs and the stop at the smallest emulated
    # fraction), error against the slowest setting of the same size where there is one (the
    # same specimens: numerics only), else against the reference (specimen size and seed too).
    plot_stop = min(args.stop) if args.stop else None
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    for ax, (kc, kw, label) in zip(axes, (("err_c_ref_MPa", "err_c_w4000_MPa", "error of c [MPa]"),
                                          ("err_phi_ref_deg", "err_phi_w4000_deg", "error of phi [deg]"))):
        for s_, r in zip(sorted(settings, key=lambda s: (s.width, -s.rate, s.dt, s.stop or 0)), rows):
            if s_.stop not in (None, plot_stop):
                continue
            same_size = s_.width == 4000
            v = r[kw] if same_size else r[kc]
            if not (isinstance(v, float) and math.isfinite(v)):
                continue
            colour = {2000: "C2", 2800: "C3", 4000: "C0", 5600: "C1"}.get(int(s_.width), "C7")
            marker = "^" if s_.dt != 0.05 else ("s" if s_.rate != 2e-5 else "o")
            face = "none" if s_.stop else colour
            ax.plot(r["suite_time_quiet_s"], max(v, 1e-3), marker, color=colour, mfc=face, ms=6)
            short = s_.name.replace("_dt0.05", "").replace("W", "")
            ax.annotate(short, (r["suite_time_quiet_s"], max(v, 1e-3)), fontsize=5.5, xytext=(3, 2),
                        textcoords="offset points")
        ax.axhline(0.3, color="grey", ls="--", lw=0.8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(f"one five-pressure suite on one core [s] (particle-steps / {args.psps:.3g})")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, which="both")
    handles = [plt.Line2D([], [], ls="", marker="o", color=c, label=f"width {w} m")
               for w, c in ((2000, "C2"), (2800, "C3"), (4000, "C0"), (5600, "C1"))]
    handles += [plt.Line2D([], [], ls="", marker="s", color="k", label="rate varied"),
                plt.Line2D([], [], ls="", marker="^", color="k", label="dt varied"),
                plt.Line2D([], [], ls="", marker="o", color="k", mfc="none",
                           label=f"post-peak stop {plot_stop:g}" if plot_stop else "stopped")]
    axes[0].legend(handles=handles, fontsize=7)
    fig.suptitle("Biaxial suite, paper material, 10-80 MPa: cost against error (4 km wide: against 1e-5 /s on "
                 f"the same specimens; others: against {args.reference}, specimen and seed included). "
                 "Dashed: 0.3", fontsize=8)
    fig.tight_layout()
    png_path = os.path.join(args.outdir, "speed_vs_error.png")
    fig.savefig(png_path, dpi=130)
    for p in (csv_path, md_path, png_path):
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
