#!/usr/bin/env python3
"""Draw the figures of a demcal lab test (ucs, brazilian or repose): curves, fracture patterns, heaps.

    /usr/bin/python3 reports/lab/plot_lab.py DIR [--quiet]
    /usr/bin/python3 reports/lab/plot_lab.py --self-test

Writes, for a `demcal ucs` folder, DIR/stress_strain.png (axial stress against axial strain
with the tangent of Young's modulus at 50 % of the peak and the crack initiation marked;
lateral and volumetric strains; broken bonds) and DIR/fracture.png; for a `demcal brazilian`
folder, DIR/force_displacement.png (platen force and nominal tensile stress 2F/(pi D t)
against the platen displacement; broken bonds) and DIR/fracture.png (the final particles as
small dots and the broken bonds coloured by mode, with the central band of the crack check);
for a `demcal repose` folder, DIR/heap.png (the first seed's final particles, the free surface
of every seed, the fitted flank lines with their angles, and the rest ratio of the collapse).
Prints the paths unless --quiet. Needs only numpy and matplotlib (Agg backend). Exits with
status 2 and a message naming the file and the problem on missing or bad input.

Conventions: compression positive for stress and strain (a lateral expansion is a negative
lateral strain). Stresses in Pa in the files, MPa and percent in the figures.

Inputs (written by experiments/lab/lab_test.h write_lab_outputs; docs/lab-tests.md)
------
DIR/summary.json: {"test": "ucs" | "brazilian", "material": ..., "options": {...},
    "seeds": [{"seed": 1, "status": "ok", "properties": {name: {"value", "unit"}},
               "run": {name: {"value", "unit"}}, "curve": "curves/ucs_seed1.csv",
               "tables": {"breaks": "curves/ucs_seed1_breaks.csv",
                          "particles": "curves/ucs_seed1_particles.csv"}}, ...]}
    A seed whose status is not "ok" is drawn dashed and gets no markers; values may be null.
Curve CSV: '#' comment lines, a header of name[unit] columns read by name, numeric rows.
    ucs: axial_strain[-], lateral_strain[-], volumetric_strain[-], axial_stress[Pa],
         bonds_broken_tension[-], bonds_broken_shear[-];
    brazilian: platen_displacement[m], force[N], tensile_stress[Pa], bonds_broken_tension[-],
         bonds_broken_shear[-];
    repose: x[m], surface_height[m] (the surface above the base, 0 for an empty bin).
breaks CSV: step[-], x[m], y[m], mode[-] (0 tension, 1 shear); particles CSV: x[m], y[m],
    radius[m]; history CSV (repose): time[s], rest_ratio[-], particles[-].
repose run figures used: base_y [m] (heights are above it), base_left, base_right [m],
    fit_<left|right>_slope [-], fit_<left|right>_intercept [m] (surface_height = intercept +
    slope x), fit_<left|right>_x_min, fit_<left|right>_x_max [m].
"""
import argparse
import json
import os
import sys
import tempfile

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
from matplotlib.lines import Line2D  # noqa: E402

MPA_PER_UNIT = {"Pa": 1e-6, "kPa": 1e-3, "MPa": 1.0, "GPa": 1e3}
CURVE_COLUMNS = {
    "ucs": ("axial_strain", "lateral_strain", "volumetric_strain", "axial_stress",
            "bonds_broken_tension", "bonds_broken_shear"),
    "brazilian": ("platen_displacement", "force", "tensile_stress",
                  "bonds_broken_tension", "bonds_broken_shear"),
    "repose": ("x", "surface_height"),
}
TABLE_COLUMNS = {"breaks": ("x", "y", "mode", "step"), "particles": ("x", "y", "radius"),
                 "history": ("time", "rest_ratio", "particles")}
STRESS_COLUMNS = ("axial_stress", "tensile_stress")
MODE_COLOURS = {0: ("tab:red", "tension"), 1: ("tab:blue", "shear")}


# The strict CSV reader and its error type are the biaxial figures' (one reader for all).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "biaxial"))
from plot_biaxial import InputError, read_table  # noqa: E402


def column(table, name, path, stress=False):
    """Column `name` of a read_table result; a stress column is converted to MPa."""
    if name not in table:
        raise InputError(f"{path}: no column '{name}' (have: {', '.join(table)})")
    unit, values = table[name]
    if not stress:
        return values
    if unit not in MPA_PER_UNIT:
        raise InputError(f"{path}: column '{name}' has unit '{unit}', expected one of "
                         f"{', '.join(MPA_PER_UNIT)}")
    return values * MPA_PER_UNIT[unit]


def read_curve(path, test):
    """Curve CSV -> dict of the test's columns (stresses in MPa, others as in the file)."""
    table = read_table(path)
    return {name: column(table, name, path, stress=name in STRESS_COLUMNS)
            for name in CURVE_COLUMNS[test]}


def value(entry, group, key):
    """entry[group][key]["value"] as a float, or None when missing or null."""
    item = (entry.get(group) or {}).get(key)
    if not isinstance(item, dict):
        return None
    v = item.get("value")
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def read_summary(directory):
    """DIR/summary.json -> (summary, seeds); each seed: number, ok, curve and its tables.

    Curves and tables are read when the summary names them (breaks, particles and history may
    be None).
    """
    path = os.path.join(directory, "summary.json")
    try:
        with open(path) as f:
            summary = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})")
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: invalid JSON ({e})")
    test = summary.get("test")
    if test not in CURVE_COLUMNS:
        raise InputError(f"{path}: 'test' is {json.dumps(test)}, expected one of "
                         f"{', '.join(CURVE_COLUMNS)}")
    if not isinstance(summary.get("seeds"), list) or not summary["seeds"]:
        raise InputError(f"{path}: 'seeds' missing or empty")
    seeds = []
    for i, s in enumerate(summary["seeds"]):
        if not isinstance(s, dict) or "seed" not in s or "status" not in s:
            raise InputError(f"{path}: seeds[{i}] needs 'seed' and 'status'")
        seed = {"seed": s["seed"], "ok": s["status"] == "ok", "status": s["status"],
                "entry": s, "curve": None, "breaks": None, "particles": None, "history": None}
        if s.get("curve"):
            seed["curve"] = read_curve(os.path.join(directory, s["curve"]), test)
        tables = s.get("tables") or {}
        for name, cols in TABLE_COLUMNS.items():
            if tables.get(name):
                p = os.path.join(directory, tables[name])
                t = read_table(p, allow_empty=True)
                seed[name] = {c: column(t, c, p) for c in cols}
        seeds.append(seed)
    return summary, seeds


def style(seed, first):
    return {"lw": 1.6 if first else 0.8, "alpha": 1.0 if first else 0.5,
            "ls": "-" if seed["ok"] else "--"}


def status_handles(seeds):
    handles = []
    if len(seeds) > 1:
        handles.append(Line2D([], [], color="k", lw=1.6, label=f"seed {seeds[0]['seed']}"))
        handles.append(Line2D([], [], color="k", lw=0.8, alpha=0.5, label="other seeds"))
    if any(not s["ok"] for s in seeds):
        handles.append(Line2D([], [], color="k", ls="--", label="not finished"))
    return handles


def plot_ucs(summary, seeds, out):
    """Stress-strain with the tangent at 50 % and the crack initiation; strains; breaks."""
    fig, (top, middle, bottom) = plt.subplots(3, 1, sharex=True, figsize=(6.5, 8.0),
                                              gridspec_kw={"height_ratios": [3, 2, 1.5]})
    drawn = [s for s in seeds if s["curve"] is not None]
    for k, s in enumerate(drawn):
        c, first = s["curve"], k == 0
        eps = 100 * c["axial_strain"]
        colour = "k" if first else "0.4"
        top.plot(eps, c["axial_stress"], color=colour, **style(s, first))
        middle.plot(eps, 100 * c["lateral_strain"], color="tab:green", **style(s, first))
        middle.plot(eps, 100 * c["volumetric_strain"], color="tab:purple", **style(s, first))
        bottom.plot(eps, c["bonds_broken_tension"], color="tab:red", **style(s, first))
        bottom.plot(eps, c["bonds_broken_shear"], color="tab:blue", **style(s, first))
        if not s["ok"] or not first:
            continue
        e = s["entry"]
        ucs, strain_peak = value(e, "properties", "ucs"), value(e, "properties", "axial_strain_at_peak")
        youngs = value(e, "properties", "youngs_modulus")
        x50, y50 = value(e, "run", "modulus_fit_axial_strain"), value(e, "run", "modulus_fit_axial_stress")
        ci, ci_strain = value(e, "properties", "crack_initiation_stress"), value(e, "run", "crack_initiation_axial_strain")
        nu = value(e, "properties", "poisson_ratio")
        if ucs is not None and strain_peak is not None:
            top.plot(100 * strain_peak, ucs * 1e-6, "o", color="k", ms=6, zorder=4,
                     label=f"UCS = {ucs * 1e-6:.3g} MPa")
        if None not in (youngs, x50, y50, ucs):
            # sigma = y50 + E (eps - x50), drawn from zero stress to 90 % of the peak.
            eps_line = np.array([x50 - y50 / youngs, x50 + (0.9 * ucs - y50) / youngs])
            label = f"tangent at 50 %: E = {youngs * 1e-9:.3g} GPa"
            if nu is not None:
                label += f", $\\nu$ = {nu:.3g}"
            top.plot(100 * eps_line, 1e-6 * (y50 + youngs * (eps_line - x50)), color="tab:orange",
                     lw=1.2, ls="-.", label=label)
            top.plot(100 * x50, 1e-6 * y50, "s", color="tab:orange", ms=5)
        if ci is not None and ci_strain is not None:
            top.plot(100 * ci_strain, ci * 1e-6, "v", color="tab:red", ms=7, zorder=4,
                     label=f"crack initiation {ci * 1e-6:.3g} MPa")
            for ax in (top, bottom):
                ax.axvline(100 * ci_strain, color="tab:red", lw=0.6, alpha=0.5)
    handles, _ = top.get_legend_handles_labels()
    top.legend(handles=handles + status_handles(drawn), fontsize=8, loc="lower right")
    top.set_ylabel("axial stress [MPa]")
    top.set_ylim(bottom=0)
    middle.axhline(0, color="0.6", lw=0.6)
    middle.plot([], [], color="tab:green", label="lateral")
    middle.plot([], [], color="tab:purple", label="volumetric")
    middle.legend(fontsize=8)
    middle.set_ylabel("strain [%]\n(compression +)")
    bottom.plot([], [], color="tab:red", label="tension")
    bottom.plot([], [], color="tab:blue", label="shear")
    bottom.legend(fontsize=8)
    bottom.set_ylabel("broken bonds [-]")
    bottom.set_xlabel("axial strain [%]")
    bottom.set_xlim(left=0)
    for ax in (top, middle, bottom):
        ax.grid(alpha=0.3)
    thickness = value(seeds[0]["entry"], "run", "thickness")
    top.set_title(f"{summary.get('material', '?')}: unconfined compression"
                  + (f" (t = {thickness:g} m)" if thickness else ""))
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def plot_brazilian(summary, seeds, out):
    """Platen force (and nominal tensile stress) against platen displacement; breaks."""
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6.5, 6.0),
                                      gridspec_kw={"height_ratios": [3, 1.5]})
    drawn = [s for s in seeds if s["curve"] is not None]
    right = top.twinx()
    for k, s in enumerate(drawn):
        c, first = s["curve"], k == 0
        colour = "k" if first else "0.4"
        top.plot(c["platen_displacement"], c["force"] * 1e-9, color=colour, **style(s, first))
        right.plot(c["platen_displacement"], c["tensile_stress"], alpha=0.0)
        bottom.plot(c["platen_displacement"], c["bonds_broken_tension"], color="tab:red", **style(s, first))
        bottom.plot(c["platen_displacement"], c["bonds_broken_shear"], color="tab:blue", **style(s, first))
        if s["ok"] and first:
            e = s["entry"]
            force, u = value(e, "properties", "peak_force"), value(e, "properties", "platen_displacement_at_peak")
            strength = value(e, "properties", "tensile_strength")
            if None not in (force, u, strength):
                top.plot(u, force * 1e-9, "o", color="k", ms=6, zorder=4,
                         label=f"peak: T = 2F/($\\pi$Dt) = {strength * 1e-6:.3g} MPa")
    # The right axis is the left one scaled by 2 / (pi D t): the same curve in MPa.
    y0, y1 = top.get_ylim()
    top.set_ylim(0, y1)
    if drawn:
        c = drawn[0]["curve"]
        positive = c["force"] > 0
        if np.any(positive):
            scale = np.median(c["tensile_stress"][positive] / (c["force"][positive] * 1e-9))
            right.set_ylim(0, y1 * scale)
    right.set_ylabel("nominal tensile stress 2F/($\\pi$Dt) [MPa]")
    handles, _ = top.get_legend_handles_labels()
    top.legend(handles=handles + status_handles(drawn), fontsize=8, loc="upper left")
    top.set_ylabel("platen force [GN]")
    bottom.plot([], [], color="tab:red", label="tension")
    bottom.plot([], [], color="tab:blue", label="shear")
    bottom.legend(fontsize=8)
    bottom.set_ylabel("broken bonds [-]")
    bottom.set_xlabel("platen displacement [m]")
    bottom.set_xlim(left=0)
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    diameter = value(seeds[0]["entry"], "run", "diameter")
    top.set_title(f"{summary.get('material', '?')}: Brazilian test"
                  + (f" (D = {diameter:.4g} m)" if diameter else ""))
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def plot_fracture(summary, seeds, out):
    """The first seed with tables: final particles as dots, broken bonds by mode."""
    seed = next((s for s in seeds if s["particles"] is not None and s["breaks"] is not None), None)
    fig, ax = plt.subplots(figsize=(5.5, 6.5) if summary["test"] == "ucs" else (6.0, 6.0))
    if seed is None:
        ax.text(0.5, 0.5, "no particle or break table", ha="center", va="center", transform=ax.transAxes)
    else:
        p, b = seed["particles"], seed["breaks"]
        ax.scatter(p["x"], p["y"], s=3, color="0.7", lw=0, label=f"particles ({len(p['x'])})")
        for mode, (colour, name) in MODE_COLOURS.items():
            sel = b["mode"] == mode
            ax.scatter(b["x"][sel], b["y"][sel], s=5, color=colour, lw=0,
                       label=f"broken in {name} ({int(np.sum(sel))})")
        e = seed["entry"]
        centre, diameter = value(e, "run", "centre_x"), value(e, "run", "diameter")
        band = (summary.get("options") or {}).get("crack_band_half_width", {}).get("value")
        if summary["test"] == "brazilian" and None not in (centre, diameter) and isinstance(band, (int, float)):
            for side in (-1, 1):
                ax.axvline(centre + side * band * diameter, color="k", lw=0.6, ls=":")
            fraction = value(e, "properties", "central_break_fraction")
            if fraction is not None:
                ax.plot([], [], color="k", lw=0.6, ls=":", label=f"central band: {100 * fraction:.0f} % of breaks")
        ax.set_title(f"{summary.get('material', '?')} {summary['test']}, seed {seed['seed']}: "
                     "fracture pattern at the end", fontsize=10)
        ax.legend(fontsize=7, loc="upper right", markerscale=3)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def plot_repose(summary, seeds, out):
    """The heap of the first seed (particles, surface, fitted flanks) and the rest ratio."""
    from matplotlib.collections import EllipseCollection
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(10.0, 5.5), gridspec_kw={"height_ratios": [1.6, 1]})
    first = next((s for s in seeds if s["particles"] is not None), None)
    base_y = value(first["entry"], "run", "base_y") if first else None
    base_y = base_y if base_y is not None else 0.0
    cm = 100.0
    if first is not None:
        p = first["particles"]
        if len(p["x"]):
            # Discs to scale: widths and heights in data units (cm).
            diameters = 2 * cm * p["radius"]
            top.add_collection(EllipseCollection(diameters, diameters, np.zeros_like(diameters), units="xy",
                                                 offsets=np.column_stack([cm * p["x"], cm * (p["y"] - base_y)]),
                                                 offset_transform=top.transData, facecolors="0.75",
                                                 edgecolors="none"))
            top.plot([], [], "o", color="0.75", ms=5, label=f"particles ({len(p['x'])})")
    drawn = [s for s in seeds if s["curve"] is not None]
    for k, s in enumerate(drawn):
        c, is_first = s["curve"], k == 0
        top.step(cm * c["x"], cm * c["surface_height"], where="mid", color="k" if is_first else "0.45",
                 **style(s, is_first), label="free surface (top per bin)" if is_first else None)
        if not is_first:
            continue
        # The fits of a seed that did not finish (e.g. frictionless grains still spreading)
        # are drawn dashed: a measurement at the time limit, not at rest.
        e, ls = s["entry"], "-" if s["ok"] else "--"
        for side, colour in (("left", "tab:red"), ("right", "tab:blue")):
            slope, intercept = value(e, "run", f"fit_{side}_slope"), value(e, "run", f"fit_{side}_intercept")
            x0, x1 = value(e, "run", f"fit_{side}_x_min"), value(e, "run", f"fit_{side}_x_max")
            angle = value(e, "properties", f"repose_angle_{side}_deg")
            if None in (slope, intercept, x0, x1):
                continue
            pad = 0.15 * (x1 - x0)
            xs = np.array([x0 - pad, x1 + pad])
            top.plot(cm * xs, cm * (intercept + slope * xs), color=colour, lw=1.8, ls=ls,
                     label=f"{side} flank fit: {angle:.3g} deg" if angle is not None else f"{side} flank fit")
            top.plot(cm * np.array([x0, x1]), cm * (intercept + slope * np.array([x0, x1])), "|", color=colour, ms=10)
    first_entry = drawn[0]["entry"] if drawn else (first["entry"] if first else {})
    left, right = value(first_entry, "run", "base_left"), value(first_entry, "run", "base_right")
    if left is not None and right is not None:
        top.plot([cm * left, cm * right], [0, 0], color="k", lw=2.5, solid_capstyle="butt", label="base")
    # The view: the heap (its particles, else its surface) with a margin, to scale.
    if first is not None and len(first["particles"]["x"]):
        p = first["particles"]
        x0, x1 = np.min(p["x"] - p["radius"]), np.max(p["x"] + p["radius"])
        y1 = np.max(p["y"] + p["radius"]) - base_y
    elif drawn and np.any(drawn[0]["curve"]["surface_height"] > 0):
        c = drawn[0]["curve"]
        occupied = c["x"][c["surface_height"] > 0]
        x0, x1, y1 = occupied.min(), occupied.max(), c["surface_height"].max()
    else:
        x0, x1, y1 = (left, right, 0.01) if left is not None and right is not None else (0.0, 0.1, 0.01)
    margin = 0.08 * (x1 - x0) + 1e-12
    top.set_xlim(cm * (x0 - margin), cm * (x1 + margin))
    top.set_ylim(-0.15 * cm * y1, 1.3 * cm * y1)
    # To scale, unless the heap is so flat that it would be a line: then the heights are
    # stretched by a whole factor, said on the axis.
    shape = 1.45 * y1 / (x1 - x0 + 2 * margin)
    stretch = max(1, int(round(0.2 / shape))) if shape > 0 else 1
    top.set_aspect(stretch, adjustable="box")
    handles, _ = top.get_legend_handles_labels()
    top.legend(handles=handles + status_handles(drawn), fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    top.set_xlabel("x [cm]")
    top.set_ylabel("height above the base [cm]" + (f"\n(heights x {stretch})" if stretch > 1 else ""))
    mean = (summary.get("summary") or {}).get("repose_angle_deg") or {}
    title = f"{summary.get('material', '?')}: angle of repose (collapse of a block)"
    if isinstance(mean.get("mean"), (int, float)):
        title += f": {mean['mean']:.3g} deg"
        if mean.get("count", 0) > 1 and isinstance(mean.get("std"), (int, float)):
            title += f" $\\pm$ {mean['std']:.2g} over {mean['count']} seeds"
    top.set_title(title, fontsize=10)
    for k, s in enumerate(x for x in seeds if x["history"] is not None):
        h = s["history"]
        positive = h["rest_ratio"] > 0
        bottom.semilogy(h["time"][positive], h["rest_ratio"][positive], color="k" if k == 0 else "0.45",
                        **style(s, k == 0))
    threshold = ((summary.get("options") or {}).get("rest_energy_ratio") or {}).get("value")
    if isinstance(threshold, (int, float)):
        bottom.axhline(threshold, color="tab:green", lw=0.8, ls=":", label=f"rest threshold {threshold:g}")
        bottom.legend(fontsize=7)
    bottom.set_xlabel("time since the release [s]")
    bottom.set_ylabel("K / (M g d) [-]")
    bottom.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def draw(directory):
    """Draws the figures of DIR; returns the paths written."""
    summary, seeds = read_summary(directory)
    names = []
    if summary["test"] == "repose":
        names.append(os.path.join(directory, "heap.png"))
        plot_repose(summary, seeds, names[-1])
        return names
    if summary["test"] == "ucs":
        names.append(os.path.join(directory, "stress_strain.png"))
        plot_ucs(summary, seeds, names[-1])
    else:
        names.append(os.path.join(directory, "force_displacement.png"))
        plot_brazilian(summary, seeds, names[-1])
    names.append(os.path.join(directory, "fracture.png"))
    plot_fracture(summary, seeds, names[-1])
    return names


def self_test():
    """Draw a synthetic UCS, Brazilian and repose folder; check that bad input is rejected."""
    with tempfile.TemporaryDirectory() as tmp:
        eps = np.linspace(0, 0.03, 40)
        stress = 1e9 * eps * np.exp(-eps / 0.015)
        rows = "\n".join(f"{e},{-0.3 * e},{0.4 * e},{s},{int(1e4 * e)},{int(3e3 * e)}"
                         for e, s in zip(eps, stress))
        ucs_dir = os.path.join(tmp, "ucs")
        os.makedirs(os.path.join(ucs_dir, "curves"))
        with open(os.path.join(ucs_dir, "curves", "c.csv"), "w") as f:
            f.write("# synthetic\naxial_strain[-],lateral_strain[-],volumetric_strain[-],axial_stress[Pa],"
                    "bonds_broken_tension[-],bonds_broken_shear[-]\n" + rows + "\n")
        with open(os.path.join(ucs_dir, "curves", "b.csv"), "w") as f:
            f.write("step[-],x[m],y[m],mode[-]\n1,10,20,0\n2,30,40,1\n")
        with open(os.path.join(ucs_dir, "curves", "p.csv"), "w") as f:
            f.write("x[m],y[m],radius[m]\n0,0,1\n10,20,1\n30,40,1\n")
        peak = int(np.argmax(stress))
        entry = {"seed": 1, "status": "ok",
                 "properties": {"ucs": {"value": stress[peak], "unit": "Pa"},
                                "axial_strain_at_peak": {"value": eps[peak], "unit": "-"},
                                "youngs_modulus": {"value": 5e8, "unit": "Pa"},
                                "poisson_ratio": {"value": 0.3, "unit": "-"},
                                "crack_initiation_stress": {"value": 0.4 * stress[peak], "unit": "Pa"}},
                 "run": {"modulus_fit_axial_strain": {"value": 0.005, "unit": "-"},
                         "modulus_fit_axial_stress": {"value": 0.5 * stress[peak], "unit": "Pa"},
                         "crack_initiation_axial_strain": {"value": 0.004, "unit": "-"},
                         "thickness": {"value": 90.0, "unit": "m"}},
                 "curve": "curves/c.csv", "tables": {"breaks": "curves/b.csv", "particles": "curves/p.csv"}}
        with open(os.path.join(ucs_dir, "summary.json"), "w") as f:
            json.dump({"test": "ucs", "material": "synthetic", "seeds": [entry, dict(entry, seed=2, status="unstable")]}, f)
        written = draw(ucs_dir)
        assert all(os.path.getsize(p) > 0 for p in written), written
        # A ragged row is an error that names the file and the line.
        with open(os.path.join(ucs_dir, "curves", "c.csv"), "a") as f:
            f.write("1,2\n")
        try:
            draw(ucs_dir)
            raise AssertionError("a ragged curve was accepted")
        except InputError as e:
            assert "c.csv:" in str(e), e
        bra_dir = os.path.join(tmp, "bra")
        os.makedirs(os.path.join(bra_dir, "curves"))
        u = np.linspace(0, 20, 30)
        force = 1e9 * u * np.exp(-u / 8)
        with open(os.path.join(bra_dir, "curves", "c.csv"), "w") as f:
            f.write("platen_displacement[m],force[N],tensile_stress[Pa],bonds_broken_tension[-],bonds_broken_shear[-]\n")
            f.write("\n".join(f"{a},{b},{b * 1.7e-6},{int(a)},0" for a, b in zip(u, force)) + "\n")
        with open(os.path.join(bra_dir, "curves", "b.csv"), "w") as f:
            f.write("step[-],x[m],y[m],mode[-]\n")
        with open(os.path.join(bra_dir, "summary.json"), "w") as f:
            json.dump({"test": "brazilian", "material": "synthetic",
                       "options": {"crack_band_half_width": {"value": 0.1, "unit": "-"}},
                       "seeds": [{"seed": 1, "status": "ok", "curve": "curves/c.csv",
                                  "properties": {"peak_force": {"value": float(force.max()), "unit": "N"},
                                                 "platen_displacement_at_peak": {"value": 8.0, "unit": "m"},
                                                 "tensile_strength": {"value": 2e6, "unit": "Pa"}},
                                  "run": {"centre_x": {"value": 0.0, "unit": "m"},
                                          "diameter": {"value": 100.0, "unit": "m"}},
                                  "tables": {"breaks": "curves/b.csv", "particles": "curves/p.csv"}}]}, f)
        try:
            draw(bra_dir)
            raise AssertionError("a missing particles table was accepted")
        except InputError as e:
            assert "p.csv" in str(e), e
        with open(os.path.join(bra_dir, "curves", "p.csv"), "w") as f:
            f.write("x[m],y[m],radius[m]\n0,0,1\n")
        written = draw(bra_dir)
        assert all(os.path.getsize(p) > 0 for p in written), written
        self_test_repose(tmp)
    print("self-test passed: synthetic ucs, brazilian and repose folders drawn, bad input rejected")


def self_test_repose(tmp):
    """A synthetic 35 degree heap: drawn; a profile without its height column is rejected."""
    rep_dir = os.path.join(tmp, "repose")
    os.makedirs(os.path.join(rep_dir, "curves"))
    r, slope, base_y = 2e-4, np.tan(np.radians(35.0)), 0.1
    xs, ys = [], []
    for row in range(40):
        y = r + row * np.sqrt(3) * r
        for x in np.arange(-0.02 + (row % 2) * r, 0.02, 2 * r):
            if y + r <= slope * (0.02 - abs(x)) + r:
                xs.append(x)
                ys.append(base_y + y)
    with open(os.path.join(rep_dir, "curves", "p.csv"), "w") as f:
        f.write("# synthetic\nx[m],y[m],radius[m]\n" + "".join(f"{x},{y},{r}\n" for x, y in zip(xs, ys)))
    bins = np.arange(-0.03 + r, 0.03, 2 * r)
    with open(os.path.join(rep_dir, "curves", "c.csv"), "w") as f:
        f.write("x[m],surface_height[m]\n" + "".join(f"{x},{max(0.0, slope * (0.02 - abs(x)))}\n" for x in bins))
    with open(os.path.join(rep_dir, "curves", "h.csv"), "w") as f:
        f.write("time[s],rest_ratio[-],particles[-]\n" + "".join(
            f"{t},{10 ** (-2 - 8 * t)},{len(xs)}\n" for t in np.linspace(0.01, 1, 50)))
    run = {"base_y": {"value": base_y, "unit": "m"}, "base_left": {"value": -0.03, "unit": "m"},
           "base_right": {"value": 0.03, "unit": "m"}}
    for side, sign in (("left", 1), ("right", -1)):
        run[f"fit_{side}_slope"] = {"value": sign * slope, "unit": "-"}
        run[f"fit_{side}_intercept"] = {"value": 0.02 * slope, "unit": "m"}
        run[f"fit_{side}_x_min"] = {"value": -0.017 if sign > 0 else 0.003, "unit": "m"}
        run[f"fit_{side}_x_max"] = {"value": -0.003 if sign > 0 else 0.017, "unit": "m"}
    entry = {"seed": 1, "status": "ok", "curve": "curves/c.csv", "run": run,
             "properties": {"repose_angle_deg": {"value": 35.0, "unit": "deg"},
                            "repose_angle_left_deg": {"value": 35.0, "unit": "deg"},
                            "repose_angle_right_deg": {"value": 35.0, "unit": "deg"}},
             "tables": {"particles": "curves/p.csv", "history": "curves/h.csv"}}
    summary = {"test": "repose", "material": "synthetic",
               "options": {"rest_energy_ratio": {"value": 1e-6, "unit": "-"}},
               "summary": {"repose_angle_deg": {"unit": "deg", "count": 2, "mean": 35.0, "std": 0.5}},
               "seeds": [entry, dict(entry, seed=2, status="not_finished", run={})]}
    with open(os.path.join(rep_dir, "summary.json"), "w") as f:
        json.dump(summary, f)
    written = draw(rep_dir)
    assert [os.path.basename(p) for p in written] == ["heap.png"], written
    assert all(os.path.getsize(p) > 0 for p in written), written
    with open(os.path.join(rep_dir, "curves", "c.csv"), "w") as f:
        f.write("x[m],height[m]\n0,0\n")
    try:
        draw(rep_dir)
        raise AssertionError("a profile without surface_height was accepted")
    except InputError as e:
        assert "c.csv" in str(e) and "surface_height" in str(e), e


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("dir", nargs="?", metavar="DIR", help="test folder with summary.json")
    parser.add_argument("--self-test", action="store_true", help="draw synthetic folders")
    parser.add_argument("--quiet", action="store_true", help="do not print the paths written")
    args = parser.parse_args()
    if args.self_test:
        self_test()
        return 0
    if args.dir is None:
        parser.error("DIR is required (or --self-test)")
    try:
        if not os.path.isdir(args.dir):
            raise InputError(f"{args.dir}: not a directory")
        written = draw(args.dir)
    except InputError as e:
        print(f"plot_lab: error: {e}", file=sys.stderr)
        return 2
    if not args.quiet:
        for path in written:
            print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
