#!/usr/bin/env python3
"""A sandbox (thrust wedge) run and its analysis from Python, drawn with matplotlib (docs/python.md).

demcal.shortening runs a sandbox file as `demcal shortening` does and analyses its snapshots
(demcal.analyze: wedge geometry, strain fields and faults, stress fields, bond breaks); this
script then draws, from the arrays it returns (and the last snapshot file for the particles):
  (a) the particles of the last snapshot by layer colour, with the surface, crest, toe and the
      fitted slope of the wedge;
  (b) the cumulative distortional strain of the last snapshot, with the principal faults
      labelled where they were last active;
  (c) the largest principal stress sigma1 of the last stress grid, compression positive;
  (d) wedge height, width and slope angle against shortening.

    PYTHONPATH=build/python python3 docs/examples/sandbox_analysis.py [--config FILE]
        [--total-shortening M] [--from FILE] [--out DIR] [--analyze-only]

Default: data/shortening/reduced.toml (507 rock discs in an 8 km box shortened 2 km; about
1 s), which CI runs. The paper's case from its initial model (about 3 minutes on 2 cores for
20 km):
    ... sandbox_analysis.py --config data/shortening/li2022.toml \
        --from ../shared/data/li2022/init5km_xyr.dat --out out/li2022_py
--analyze-only analyses and draws an existing run in OUT without running it again.
Lengths are drawn in the unit of the run's tables (km at the paper's scale, m at the
laboratory's); the arrays are in m and Pa.
"""
import argparse
import pathlib
import time

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

import demcal  # noqa: E402

root = pathlib.Path(__file__).resolve().parents[2]
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--config", default=str(root / "data/shortening/reduced.toml"))
parser.add_argument("--total-shortening", type=float, default=None, help="[m] (the config's by default)")
parser.add_argument("--from", dest="from_", default=None,
                    help="initial model file, as demcal shortening --from (e.g. the paper's init5km_xyr.dat)")
parser.add_argument("--out", default="out/sandbox_analysis")
parser.add_argument("--analyze-only", action="store_true", help="analyse the run already in OUT")
args = parser.parse_args()
out = pathlib.Path(args.out)

t0 = time.perf_counter()
if args.analyze_only:
    analysis = demcal.analyze(out / "snapshots", out=out / "analysis")
else:
    def progress(step, end):
        print(f"\r  step {step} of {end}", end="", flush=True)
    summary = demcal.shortening(args.config, out=out, from_=args.from_, total_shortening=args.total_shortening,
                                overwrite=True, progress=progress)
    print()
    if summary["termination"] != "completed":
        raise SystemExit(f"the run did not complete: {summary['message']}")
    print(f"run: {summary['shortening_m']:.0f} m of shortening, {summary['rock_particles_start']} rock "
          f"particles, {summary['bonds_broken_tension'] + summary['bonds_broken_shear']} bonds broken, "
          f"{summary['wall_time_s']:.1f} s")
    analysis = summary["analysis"]
print(f"analysis: {time.perf_counter() - t0:.1f} s in all")

unit = analysis["file_length_unit"]      # "km" or "m": the unit the figures use
scale = 1e-3 if unit == "km" else 1.0    # the arrays are in m
w = analysis["wedges"]
last = len(w["snapshot"]) - 1

# The last snapshot's particles: the run's paper-format file (x y r colour, in km).
snapshot = np.loadtxt(out / "snapshots" / w["snapshot"][last], ndmin=2)
xyr_m = snapshot[:, :3] * 1e3
colours = snapshot[:, 3].astype(int)

fig, axes = plt.subplots(2, 2, figsize=(13, 7.5), constrained_layout=True)

# (a) particles, surface, crest, toe and fitted slope
ax = axes[0, 0]
palette = plt.get_cmap("tab10")
discs = PatchCollection([Circle((x * scale, y * scale), r * scale) for x, y, r in xyr_m],
                        facecolors=[palette(c % 10) for c in colours], edgecolors="none")
ax.add_collection(discs)
surface = analysis["surfaces"][last] * scale
ax.plot(surface[:, 0], surface[:, 1], "k-", lw=0.8, label="surface")
if w["found"][last]:
    ax.plot(w["crest_x"][last] * scale, w["crest_y"][last] * scale, "r^", label="crest")
    ax.plot(w["toe_x"][last] * scale, w["toe_y"][last] * scale, "bv", label="toe")
    x = np.array([w["crest_x"][last], w["toe_x"][last]])
    ax.plot(x * scale, (w["fit_intercept"][last] + w["fit_slope"][last] * x) * scale, "r--", lw=1,
            label=f"slope {w['slope_angle_deg'][last]:.1f} deg")
ax.set_xlim(xyr_m[:, 0].min() * scale, xyr_m[:, 0].max() * scale)
ax.set_ylim(0, xyr_m[:, 1].max() * scale * 1.15)
ax.set_aspect("equal")
ax.set_title(f"(a) {w['snapshot'][last]}: {w['shortening'][last] * scale:g} {unit} of shortening")
ax.set_xlabel(f"x [{unit}]")
ax.set_ylabel(f"y [{unit}]")
ax.legend(fontsize=7, loc="upper right")

# (b) cumulative distortional strain and the faults
ax = axes[0, 1]
strain = analysis["strain"]
if strain is not None and strain["ok"]:
    s = strain["snapshots"][last]
    ox, oy = s["origin"]
    extent = [ox * scale, (ox + s["nx"] * s["cell_size"]) * scale, oy * scale, (oy + s["ny"] * s["cell_size"]) * scale]
    field = np.where(s["occupied"], np.abs(s["cumulative"]["distortional"]), np.nan)
    im = ax.imshow(field, origin="lower", extent=extent, cmap="magma_r", vmin=0, vmax=np.nanpercentile(field, 98))
    fig.colorbar(im, ax=ax, label="|distortional strain| [-]")
    f = strain["faults"]
    act = strain["activity"]
    for k in range(len(f["id"])):
        if not f["principal"][k]:
            continue
        # Where the fault was last active: its band in the last step it was active in.
        rows = np.flatnonzero(act["fault"] == k)
        x, y = act["centroid_x"][rows[-1]], act["centroid_y"][rows[-1]]
        ax.annotate(f["label"][k], (x * scale, y * scale),
                    color="tab:blue" if f["sense"][k] == "forward" else "tab:green", fontsize=9, weight="bold")
    ax.set_title(f"(b) cumulative strain; {len(f['id'])} faults, "
                 f"{int(np.sum(f['principal']))} principal (labelled where last active)")
    ax.set_aspect("equal")
else:
    ax.set_title("(b) no strain fields (fewer than two snapshots)")
ax.set_xlabel(f"x [{unit}]")
ax.set_ylabel(f"y [{unit}]")

# (c) sigma1 of the last stress grid
ax = axes[1, 0]
stress = analysis["stress"]
if stress is not None and stress["fields"]:
    sf = stress["fields"][-1]
    nx, ny = sf["ix"].max() + 1, sf["iy"].max() + 1
    grid = np.full((ny, nx), np.nan)
    grid[sf["iy"], sf["ix"]] = sf["sigma1"] / 1e6
    c = sf["cell_size"]
    im = ax.imshow(grid, origin="lower", extent=[0, nx * c * scale, 0, ny * c * scale], cmap="viridis")
    fig.colorbar(im, ax=ax, label="sigma1 [MPa], compression positive")
    ax.set_title(f"(c) {sf['file']}: sigma1 per {c:g} m cell")
    ax.set_aspect("equal")
else:
    ax.set_title("(c) no stress files")
ax.set_xlabel(f"x [{unit}]")
ax.set_ylabel(f"y [{unit}]")

# (d) wedge geometry and broken bonds against shortening
ax = axes[1, 1]
sh = w["shortening"] * scale
ax.plot(sh, w["height"] * scale, "o-", label="height")
ax.plot(sh, w["width"] * scale, "s-", label="width")
ax.set_xlabel(f"shortening [{unit}]")
ax.set_ylabel(f"[{unit}]")
twin = ax.twinx()
twin.plot(sh, w["slope_angle_deg"], "k^--", label="slope angle")
twin.set_ylabel("slope angle [deg]")
ax.legend(loc="upper left", fontsize=7)
twin.legend(loc="lower right", fontsize=7)
title = "(d) wedge geometry (Li et al. 2022, section 9)"
if stress is not None and stress["breaks"] is not None:
    title += f"; {stress['totals']['breaks']} bonds broken"
ax.set_title(title)

figure = out / "sandbox_analysis.png"
fig.savefig(figure, dpi=110)
print(f"last snapshot: height {w['height'][last] * scale:.3f} {unit}, width {w['width'][last] * scale:.3f} {unit}, "
      f"slope {w['slope_angle_deg'][last]:.2f} deg")
print(f"figure: {figure}")
