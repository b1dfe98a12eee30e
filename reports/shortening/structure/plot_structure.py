#!/usr/bin/env python3
"""The structure study's trade-off figure (README.md here), from structure_table.py's
structure_members.csv: every member of every variant as a small point, each variant's mean as a
large one (error bars: sample sd over its members), the paper's run as a star.

  (a) outline: the km (of 20) in which the height is within 5 % and the width within 1 km of the
      paper's, against the mean |height difference| [km];
  (b) structure: the structure score (the paper's four thrust onsets 1, 4, 9, 16 km matched
      within 1 km, minus the principal forward thrusts left unmatched; the paper's is 4), against the
      mean offset of the marker layers across the principal forward thrusts in the 3 km after
      their onsets [km] (discrete thrusts carry more of those 3 km);
  (c) the trade-off: outline km against the offset.

and, from structure_outline.csv, the per-km height, width and number of active forward faults of
each variant (mean +- sd band) against the paper's, with the goal's tolerance bands
(structure_outline.png).

  plot_structure.py STRUCTURE_DIR [--out FILE] [--outline V1,V2,...]
      (default STRUCTURE_DIR/structure_tradeoff.png and STRUCTURE_DIR/structure_outline.png)
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from figure_tables import InputError, read_table  # noqa: E402

NUM = ("km_outline_ok", "mean_abs_dh_km", "mean_abs_dw_km", "paper_onsets_matched", "structure_score",
       "mean_offset_km", "forward_thrusts")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder")
    ap.add_argument("--out")
    ap.add_argument("--outline", help="variants (comma-separated) of the per-km figure (default: all)")
    a = ap.parse_args()
    try:
        t = read_table(os.path.join(a.folder, "structure_members.csv"), NUM, ("variant", "member"))
    except InputError as e:
        sys.exit(f"plot_structure.py: {e}")
    variants = list(dict.fromkeys(t["variant"]))
    cmap = plt.get_cmap("tab20")
    fig, axes = plt.subplots(1, 3, figsize=(17, 5.6))
    panels = (("mean_abs_dh_km", "km_outline_ok", "mean |height - paper| [km]", "km with height within 5 % and width within 1 km [of 20]"),
              ("mean_offset_km", "structure_score", "mean offset across the principal forward thrusts, 3 km after onset [km]",
               "structure score (4 = the paper's four thrusts)"),
              ("mean_offset_km", "km_outline_ok", "mean offset across the principal forward thrusts, 3 km after onset [km]",
               "km with height within 5 % and width within 1 km [of 20]"))
    jitter = np.random.default_rng(1)
    for ax, (xk, yk, xl, yl) in zip(axes, panels):
        for n, v in enumerate(variants):
            m = np.array([x == v for x in t["variant"]])
            xs, ys = t[xk][m], t[yk][m]
            ok = np.isfinite(xs) & np.isfinite(ys)
            xs, ys = xs[ok], ys[ok]
            if not len(xs):
                continue
            if v == "paper":
                ax.plot(xs, ys, "*", ms=16, color="k", label="paper" if ax is axes[0] else None, zorder=5)
                continue
            c = cmap(n % 20)
            ax.plot(xs, ys + jitter.uniform(-0.12, 0.12, len(ys)), "o", ms=4, color=c, alpha=0.55)
            xe = xs.std(ddof=1) if len(xs) > 1 else 0.0
            ye = ys.std(ddof=1) if len(ys) > 1 else 0.0
            ax.errorbar(xs.mean(), ys.mean(), xerr=xe, yerr=ye, fmt="s", ms=8, color=c, capsize=3,
                        label=f"{v} ({len(xs)})" if ax is axes[0] else None)
        ax.set_xlabel(xl, fontsize=9)
        ax.set_ylabel(yl, fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].invert_xaxis()
    fig.legend(loc="lower center", ncol=min(7, len(variants)), fontsize=8, frameon=False)
    fig.suptitle("The paper's case: outline against thrust structure, per variant (points: members; "
                 "squares: mean +- sd; star: the paper)", fontsize=10)
    fig.tight_layout(rect=(0, 0.1, 1, 0.95))
    out = a.out or os.path.join(a.folder, "structure_tradeoff.png")
    fig.savefig(out, dpi=110)
    print(out)
    outline(a.folder, variants if not a.outline else ["paper"] + a.outline.split(","))


def outline(folder, variants):
    """Height and width per km: each variant's mean +- sd band against the paper's run."""
    try:
        t = read_table(os.path.join(folder, "structure_outline.csv"),
                       ("shortening_km", "height_km", "width_km", "paper_height_km", "paper_width_km",
                        "active_forward"),
                       ("variant",))
    except InputError as e:
        sys.exit(f"plot_structure.py: {e}")
    cmap = plt.get_cmap("tab20")
    everything = list(dict.fromkeys(t["variant"]))
    fig, axes = plt.subplots(1, 3, figsize=(20, 5.2))
    for ax, key, label in ((axes[0], "height_km", "wedge height [km]"),
                           (axes[1], "width_km", "wedge width [km]"),
                           (axes[2], "active_forward", "active forward faults (incremental |e_d| > 0.2) [-]")):
        m = np.array([v == "paper" for v in t["variant"]])
        ax.plot(t["shortening_km"][m], t[key][m], "k*-", ms=7, lw=1.5, label="paper", zorder=5)
        if key == "active_forward":
            pass
        elif key == "height_km":
            ax.fill_between(t["shortening_km"][m], 0.95 * t[key][m], 1.05 * t[key][m], color="k", alpha=0.08,
                            label="goal: +- 5 %")
        else:
            ax.fill_between(t["shortening_km"][m], t[key][m] - 1.0, t[key][m] + 1.0, color="k", alpha=0.08,
                            label="goal: +- 1 km")
        for v in variants:
            if v == "paper" or v not in everything:
                continue
            c = cmap(everything.index(v) % 20)
            m = np.array([x == v for x in t["variant"]])
            ks = np.unique(t["shortening_km"][m])
            mean = np.array([t[key][m][t["shortening_km"][m] == k].mean() for k in ks])
            sd = np.array([t[key][m][t["shortening_km"][m] == k].std(ddof=1) if (t["shortening_km"][m] == k).sum() > 1
                           else 0.0 for k in ks])
            ax.plot(ks, mean, "-", color=c, lw=1.2, label=v)
            ax.fill_between(ks, mean - sd, mean + sd, color=c, alpha=0.15)
        ax.set_xlabel("shortening [km]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2)
    fig.suptitle("Per km: each variant's mean +- sd over its members, the paper's run (stars)", fontsize=10)
    fig.tight_layout()
    out = os.path.join(folder, "structure_outline.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
