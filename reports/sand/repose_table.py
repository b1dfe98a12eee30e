#!/usr/bin/env python3
"""Angle of repose against particle friction: ours beside the companion paper's (Fig. 2).

Reads reports/sand/runs/repose*/summary.json (written by `demcal repose`, see
reports/sand/README.md) and the paper's values from ../shared/docs/li2021-sand.md (the row
"repose angle [deg]" under the row "mu"; read there, not copied here). Prints the Markdown
table of the report and, with --figure, draws the angle against mu (matplotlib).

Usage: reports/sand/repose_table.py [--runs DIR] [--paper FILE] [--figure FILE]
"""
import argparse
import json
import pathlib
import re
import sys

HERE = pathlib.Path(__file__).resolve().parent
DEFAULT_PAPER = HERE.parents[2] / "shared" / "docs" / "li2021-sand.md"


def paper_table(path):
    """(mu, angle) pairs of the paper's repose table, or [] when the file is missing."""
    if not path.exists():
        print(f"warning: {path} not found: the paper's column is left empty", file=sys.stderr)
        return []
    rows = [l for l in path.read_text().splitlines() if l.startswith("|")]
    mu = angle = None
    for l in rows:
        cells = [c.strip() for c in l.strip("|").split("|")]
        if cells[0] == "mu":
            mu = [float(c) for c in cells[1:]]
        elif cells[0].startswith("repose angle") and mu is not None:
            angle = [float(re.sub(r"[^0-9.]", "", c)) for c in cells[1:]]
            break
    if mu is None or angle is None or len(mu) != len(angle):
        sys.exit(f"error: {path}: no 'mu' / 'repose angle [deg]' table rows of equal length")
    return list(zip(mu, angle))


def load_runs(runs):
    """mu -> (angles per seed, seconds per seed, finished) for every repose run."""
    out = {}
    for p in sorted(runs.glob("repose*")):
        f = p / "summary.json"
        if not f.exists():
            continue
        s = json.loads(f.read_text())
        if s.get("test") != "repose":
            continue
        mu = s["options"]["friction"]["value"]
        if mu is None:  # the material's friction
            mu = s["seeds"][0]["run"]["base_friction"]["value"]
        angles = [x["properties"]["repose_angle_deg"]["value"] for x in s["seeds"]]
        seconds = [x["seconds"] for x in s["seeds"]]
        finished = all(x["status"] == "ok" for x in s["seeds"])
        if mu in out:
            sys.exit(f"error: two repose runs with friction {mu} in {runs}")
        out[mu] = (angles, seconds, finished, p.name)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default=str(HERE / "runs"))
    ap.add_argument("--paper", default=str(DEFAULT_PAPER))
    ap.add_argument("--figure")
    a = ap.parse_args()
    ours = load_runs(pathlib.Path(a.runs))
    if not ours:
        sys.exit(f"error: no repose run with a summary.json in {a.runs}")
    paper = dict(paper_table(pathlib.Path(a.paper)))

    print("| particle friction mu | paper [deg] | ours [deg] (mean +- sd) | seeds | finished | run |")
    print("|---|---|---|---|---|---|")
    for mu in sorted(ours):
        angles, seconds, finished, name = ours[mu]
        m = sum(angles) / len(angles)
        sd = (sum((x - m) ** 2 for x in angles) / (len(angles) - 1)) ** 0.5 if len(angles) > 1 else 0.0
        pa = f"{paper[mu]:.1f}" if mu in paper else ""
        spread = f" +- {sd:.1f}" if len(angles) > 1 else ""
        print(f"| {mu:g} | {pa} | {m:.1f}{spread} | {len(angles)} | {'yes' if finished else 'no'} | {name} |")

    if a.figure:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(5.5, 4.0))
        if paper:
            ax.plot(sorted(paper), [paper[m] for m in sorted(paper)], "s--", color="0.4",
                    label="Li et al. 2021, DEM (read from Fig. 2)")
        mus = sorted(ours)
        means = [sum(ours[m][0]) / len(ours[m][0]) for m in mus]
        ax.plot(mus, means, "o-", color="C0", label="demcal (collapse of a 10 cm x 2.5 cm block)")
        for m in mus:
            ax.plot([m] * len(ours[m][0]), ours[m][0], ".", color="C0", alpha=0.5)
            if not ours[m][2]:
                ax.annotate("not at rest", (m, sum(ours[m][0]) / len(ours[m][0])),
                            textcoords="offset points", xytext=(6, -10), fontsize=8)
        ax.axhline(40.1, color="C3", lw=0.8, ls=":", label="laboratory sand, 40.1 deg")
        ax.set_xlabel("particle friction mu [-]")
        ax.set_ylabel("angle of repose [deg]")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=120)
        print(f"\nfigure: {a.figure}")


if __name__ == "__main__":
    main()
