#!/usr/bin/python3
"""The paper's biaxial table beside ours, and how the unknowns of its procedure move c and phi.

Usage: /usr/bin/python3 reports/biaxial/paper_table.py DEFAULT_DIR [VARIANTS_DIR ...]
           [--paper data/biaxial/li2022_peaks.csv] [--out PREFIX]

DEFAULT_DIR is a `demcal biaxial data/materials/li2022.toml --seeds K` output (the defaults:
4 km x 8 km, 2e-5 /s, 20 % strain) and gives the table: per pressure the mean peak deviator
and strain at peak over the seeds (with the seed standard deviation), the envelope c and phi
pooled over the seeds, beside the paper's (PEAKS.csv, the paper's Fig. 2 read off in
li2022-model.md section 7; the paper's strains at peak are from the same section). Each
VARIANTS_DIR/<variant>/summary.json (paper_variants.sh) adds a row of c and phi, pooled and per
seed, and its difference from the variant "baseline" of the same folder on the same seeds.

Writes PREFIX.md (tables) and PREFIX.png (sigma_1 at peak against sigma_3 with the fitted
lines, ours, the paper's and the variants'). PREFIX defaults to DEFAULT_DIR/paper_table.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Axial strains at the paper's peaks, read off its Fig. 2 (li2022-model.md, section 7).
PAPER_STRAIN_AT_PEAK = {10: 0.050, 20: 0.050, 40: 0.065, 60: 0.070, 80: 0.100}


def fit(s3, s1):
    n = len(s3)
    mx, my = sum(s3) / n, sum(s1) / n
    b = sum((x - mx) * (y - my) for x, y in zip(s3, s1)) / sum((x - mx) ** 2 for x in s3)
    a = my - b * mx
    phi = math.asin((b - 1) / (b + 1))
    return a * (1 - math.sin(phi)) / (2 * math.cos(phi)), math.degrees(phi), a, b


def read_paper(path):
    with open(path) as f:
        lines = [ln for ln in f if ln.strip() and not ln.startswith("#")]
    rows = list(csv.DictReader(lines))
    s3 = [float(r["sigma3[MPa]"]) for r in rows]
    q = [float(r["deviator[MPa]"]) for r in rows]
    return s3, q


def read_suite(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        s = json.load(f)
    tests = [t for t in s["tests"] if t["termination"] == "converged"]
    return s, tests


def seed_fits(tests):
    by_seed = {}
    for t in tests:
        by_seed.setdefault(t["seed"], []).append(t)
    out = {}
    for seed, ts in by_seed.items():
        if len(ts) >= 2:
            c, phi, _, _ = fit([t["confining_pressure"] * 1e-6 for t in ts],
                               [(t["confining_pressure"] + t["peak_deviator"]) * 1e-6 for t in ts])
            out[seed] = (c, phi)
    return out


def mean_std(v):
    if not v:
        return math.nan, math.nan
    m = sum(v) / len(v)
    return m, (math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("default_dir")
    ap.add_argument("variants", nargs="*")
    ap.add_argument("--paper", default=os.path.join(os.path.dirname(__file__), "..", "..", "data",
                                                     "biaxial", "li2022_peaks.csv"))
    ap.add_argument("--out")
    args = ap.parse_args()
    prefix = args.out or os.path.join(args.default_dir, "paper_table")
    try:
        p3, pq = read_paper(args.paper)
        summary, tests = read_suite(args.default_dir)
    except (OSError, KeyError, ValueError) as e:
        print(f"paper_table: error: {e}", file=sys.stderr)
        return 2
    pc, pphi, pa, pb = fit(p3, [s + q for s, q in zip(p3, pq)])
    seeds = sorted({t["seed"] for t in tests})
    opt, spec = summary["options"]["test"], summary["options"]["specimen"]
    md = [f"Ours: `demcal biaxial` of {summary['material_file']} ({max(t['particles'] for t in tests)} "
          f"particles, {spec['width_m'] / 1000:g} km x {spec['height_m'] / 1000:g} km, compaction "
          f"{spec['compaction_stress_Pa'] * 1e-6:g} MPa, {opt['strain_rate_per_s']:g} /s to "
          f"{100 * opt['max_axial_strain']:g} %, bonds "
          f"{'at sigma_3' if opt['bond_after_confinement'] else 'at the compaction stress'}, wall friction "
          f"{opt['wall_friction']:g}, t = {summary['thickness_m']:g} m), "
          f"mean (std) over seeds {', '.join(map(str, seeds))}.", "",
          "| sigma_3 [MPa] | paper peak q [MPa] | ours peak q [MPa] | ours - paper | "
          "paper eps_a at peak | ours eps_a at peak |", "|---|---|---|---|---|---|"]
    for s3, q in zip(p3, pq):
        ts = [t for t in tests if abs(t["confining_pressure"] * 1e-6 - s3) < 1e-9]
        mq, sq = mean_std([t["peak_deviator"] * 1e-6 for t in ts])
        me, se = mean_std([t["axial_strain_at_peak"] for t in ts])
        md.append(f"| {s3:g} | {q:.1f} | {mq:.1f} ({sq:.1f}) | {100 * (mq / q - 1):+.0f} % | "
                  f"{PAPER_STRAIN_AT_PEAK.get(int(s3), math.nan):.3f} | {me:.3f} ({se:.3f}) |")
    env = summary["envelope"]
    sf = seed_fits(tests)
    mc, sc = mean_std([v[0] for v in sf.values()])
    mp, sp = mean_std([v[1] for v in sf.values()])
    md += ["", "| | c [MPa] | phi [deg] |", "|---|---|---|",
           f"| paper (fit of its five peaks) | {pc:.2f} | {pphi:.2f} |",
           f"| ours, pooled over seeds | {env['cohesion'] * 1e-6:.2f} | {env['friction_angle_deg']:.2f} |",
           f"| ours, per seed mean (std) | {mc:.2f} ({sc:.2f}) | {mp:.2f} ({sp:.2f}) |",
           "| ours, per seed | " + ", ".join(f"{sf[k][0]:.2f}" for k in sorted(sf)) + " | " +
           ", ".join(f"{sf[k][1]:.2f}" for k in sorted(sf)) + " |"]

    fig, ax = plt.subplots(figsize=(6.5, 5))
    xs = [0, 90]
    ax.plot(p3, [s + q for s, q in zip(p3, pq)], "ks", label=f"paper: c {pc:.2f} MPa, phi {pphi:.2f} deg")
    ax.plot(xs, [pa + pb * x for x in xs], "k--", lw=1)
    ours3 = [t["confining_pressure"] * 1e-6 for t in tests]
    ours1 = [(t["confining_pressure"] + t["peak_deviator"]) * 1e-6 for t in tests]
    oc, ophi, oa, ob = fit(ours3, ours1)
    ax.plot(ours3, ours1, "o", color="C0", alpha=0.6,
            label=f"demcal defaults ({len(seeds)} seeds): c {oc:.2f} MPa, phi {ophi:.2f} deg")
    ax.plot(xs, [oa + ob * x for x in xs], "-", color="C0", lw=1)

    for vdir in args.variants:
        names = sorted(n for n in os.listdir(vdir) if os.path.isfile(os.path.join(vdir, n, "summary.json")))
        if not names:
            continue
        base = seed_fits(read_suite(os.path.join(vdir, "baseline"))[1]) if "baseline" in names else {}
        md += ["", f"Variants in {vdir} (paired on the same seeds against its baseline):", "",
               "| variant | c [MPa] pooled | phi [deg] pooled | dc vs baseline | dphi vs baseline | "
               "per seed c/phi | converged | bonds per particle |",
               "|---|---|---|---|---|---|---|---|"]
        for k, name in enumerate(names):
            s, ts = read_suite(os.path.join(vdir, name))
            fits = seed_fits(ts)
            common = sorted(set(fits) & set(base))
            dc = (sum(fits[x][0] - base[x][0] for x in common) / len(common)) if common else math.nan
            dp = (sum(fits[x][1] - base[x][1] for x in common) / len(common)) if common else math.nan
            e = s["envelope"]
            bonds = [t["bonds_created"] / t["particles"] for t in ts if t["particles"]]
            conv = sum(t["termination"] == "converged" for t in s["tests"])
            c_txt = f"{e['cohesion'] * 1e-6:.2f}" if e.get("cohesion") is not None else "-"
            p_txt = f"{e['friction_angle_deg']:.2f}" if e.get("friction_angle_deg") is not None else "-"
            md.append(f"| {name} | {c_txt} | {p_txt} | {dc:+.2f} | {dp:+.2f} | " +
                      "; ".join(f"{fits[x][0]:.2f}/{fits[x][1]:.2f}" for x in sorted(fits)) +
                      f" | {conv}/{len(s['tests'])} | {mean_std(bonds)[0]:.2f} |")
            if len(ts) >= 2:
                v3 = [t["confining_pressure"] * 1e-6 for t in ts]
                v1 = [(t["confining_pressure"] + t["peak_deviator"]) * 1e-6 for t in ts]
                _, _, va, vb = fit(v3, v1)
                ax.plot(xs, [va + vb * x for x in xs], ":", color=f"C{(k + 1) % 10}", lw=1.2,
                        label=f"variant {name}")
    ax.set_xlabel("sigma_3 [MPa]")
    ax.set_ylabel("sigma_1 at peak [MPa]")
    ax.set_xlim(0, 90)
    ax.set_ylim(0, 200)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("Peak strength of the paper's material: paper against demcal "
                 f"(t = {summary['thickness_m']:g} m)", fontsize=9)
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=130)
    with open(prefix + ".md", "w") as f:
        f.write("\n".join(md) + "\n")
    print(prefix + ".md")
    print(prefix + ".png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
