#!/usr/bin/env python3
"""Draw the figures of a demcal sensitivity analysis (calibration/sensitivity.h).

    /usr/bin/python3 reports/calibration/plot_sensitivity.py DIR [--quiet]

Reads the CSV files in DIR and writes, beside them:
    tornado.png          normalised mu* per parameter (horizontal bars, largest on top), one
                         panel per output                                  <- morris.csv
    morris.png           mu* against sigma, one panel per output, points labelled by
                         parameter; points above the line sigma = mu* act non-linearly or
                         through interactions                              <- morris.csv
    oat.png              grid of panels, output (rows) against the physical value of each
                         parameter (columns); log x-axis when a parameter's values span more
                         than a factor 10; failed points are left out      <- oat.csv
    identifiability.png  1-sigma half-widths in unit-cube units (log axis), the constrained
                         threshold 0.25, unbounded parameters drawn to the edge (only when
                         identifiability.csv is present)
and prints their paths (not with --quiet). A missing morris.csv or oat.csv skips its figures;
with neither, or with a malformed file, the script exits with status 2 and a message naming
the file and the problem. Needs only numpy and matplotlib (Agg backend, headless).

Inputs ('#' comment lines, then a header; units in brackets, name[unit]):
    morris.csv: parameter,output,output_unit,mu[output_unit],mu_star[output_unit],
                sigma[output_unit],mu_star_normalised[-],effects[-],skipped[-]
    oat.csv:    parameter,parameter_unit,level[-],u[-],value[parameter_unit],status,
                <output>[unit],...
    identifiability.csv: parameter,parameter_unit,centre_u[-],centre[parameter_unit],
                half_width_unit[-],half_width[parameter_unit],constrained,null_space_share[-]
Numbers may be "nan" or "inf" (an undefined statistic, an unbounded half-width).
"""
import argparse
import math
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

CONSTRAINED_HALF_WIDTH = 0.25  # [unit-cube units], as IdentifiabilityOptions


class InputError(Exception):
    """A missing or malformed input file; the message names the file and the problem."""


def split_header(entry):
    """'name[unit]' -> ('name', 'unit'); 'name' -> ('name', None)."""
    entry = entry.strip()
    if entry.endswith("]") and "[" in entry:
        name, _, unit = entry[:-1].partition("[")
        return name, unit
    return entry, None


def read_csv(path):
    """A CSV of '#' comments and a header -> (header entries, list of rows as field lists)."""
    try:
        with open(path) as f:
            lines = [(n, s.rstrip("\n")) for n, s in enumerate(f, 1)]
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})")
    lines = [(n, s) for n, s in lines if s.strip() and not s.startswith("#")]
    if not lines:
        raise InputError(f"{path}: no header line")
    header = [h.strip() for h in lines[0][1].split(",")]
    rows = []
    for n, s in lines[1:]:
        fields = [x.strip() for x in s.split(",")]
        if len(fields) != len(header):
            raise InputError(f"{path}:{n}: {len(fields)} fields, header has {len(header)}")
        rows.append((n, fields))
    if not rows:
        raise InputError(f"{path}: header but no data rows")
    return header, rows


def index_of(header, name, path):
    """Position of the column whose name (without unit) is `name`."""
    for i, h in enumerate(header):
        if split_header(h)[0] == name:
            return i
    raise InputError(f"{path}: no column '{name}' (have: {', '.join(header)})")


def number(text, path, line):
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{path}:{line}: '{text}' is not a number")


def read_morris(path):
    """morris.csv -> {output: {"unit": u, "parameters": [...], "mu_star": [...], ...}} in file order."""
    header, rows = read_csv(path)
    col = {k: index_of(header, k, path) for k in
           ("parameter", "output", "output_unit", "mu", "mu_star", "sigma", "mu_star_normalised")}
    outputs = {}
    for n, f in rows:
        o = outputs.setdefault(f[col["output"]], {"unit": f[col["output_unit"]], "parameters": [],
                                                  "mu_star": [], "sigma": [], "normalised": []})
        o["parameters"].append(f[col["parameter"]])
        o["mu_star"].append(number(f[col["mu_star"]], path, n))
        o["sigma"].append(number(f[col["sigma"]], path, n))
        o["normalised"].append(number(f[col["mu_star_normalised"]], path, n))
    return outputs


def read_oat(path):
    """oat.csv -> (parameters {name: (unit, values, ok mask)}, outputs [(name, unit)], {name: values per parameter})."""
    header, rows = read_csv(path)
    ip = index_of(header, "parameter", path)
    iu = index_of(header, "parameter_unit", path)
    iv = index_of(header, "value", path)
    ist = index_of(header, "status", path)
    outputs = [split_header(h) for h in header[ist + 1:]]
    if not outputs:
        raise InputError(f"{path}: no output columns after 'status'")
    for name, unit in outputs:
        if unit is None:
            raise InputError(f"{path}: output column '{name}' has no [unit]")
    params = {}
    for n, f in rows:
        p = params.setdefault(f[ip], {"unit": f[iu], "value": [], "ok": [], "y": [[] for _ in outputs]})
        p["value"].append(number(f[iv], path, n))
        p["ok"].append(f[ist] == "ok")
        for k in range(len(outputs)):
            p["y"][k].append(number(f[ist + 1 + k], path, n))
    return params, outputs


def read_identifiability(path):
    header, rows = read_csv(path)
    ip = index_of(header, "parameter", path)
    ih = index_of(header, "half_width_unit", path)
    ic = index_of(header, "constrained", path)
    return [(f[ip], number(f[ih], path, n), f[ic] == "1") for n, f in rows]


def panel_grid(count, columns, panel, pad, title=0.45):
    """A figure of `count` axes in a grid of at most `columns` columns, laid out by hand.

    panel = (width, height) of the plotting area and pad = (left, bottom, right, top) around
    it in each cell [inch]; `title` is the room above the grid for the figure title [inch].
    (Fixed margins instead of tight_layout, which costs most of the script's run time.)
    Returns (figure, axes in row-major order).
    """
    cols = max(1, min(count, columns))
    rows = int(math.ceil(count / cols))
    cell_w = pad[0] + panel[0] + pad[2]
    cell_h = pad[1] + panel[1] + pad[3]
    fig_w, fig_h = cols * cell_w, rows * cell_h + title
    fig = plt.figure(figsize=(fig_w, fig_h))
    axes = []
    for i in range(count):
        r, c = divmod(i, cols)
        x0 = c * cell_w + pad[0]
        y0 = fig_h - title - (r + 1) * cell_h + pad[1]
        axes.append(fig.add_axes([x0 / fig_w, y0 / fig_h, panel[0] / fig_w, panel[1] / fig_h]))
    return fig, axes


def suptitle(fig, text):
    fig.suptitle(text, y=1.0 - 0.12 / fig.get_figheight(), va="top")


def label(name, unit):
    return f"{name} [{unit}]"


def label_width(names, fontsize=8):
    """Rough width of the longest tick label [inch] (0.6 em per character)."""
    return 0.6 * fontsize / 72.0 * max([len(n) for n in names] + [1])


def plot_tornado(morris, out):
    names = [p for o in morris.values() for p in o["parameters"]]
    count = max(len(o["parameters"]) for o in morris.values())
    fig, axes = panel_grid(len(morris), 2, (3.4, 0.3 * count + 0.3),
                           (label_width(names) + 0.25, 0.5, 0.25, 0.35))
    for ax, (output, o) in zip(axes, morris.items()):
        value = np.array(o["normalised"], float)
        shown = np.where(np.isfinite(value), value, 0.0)
        order = np.argsort(-shown, kind="stable")[::-1]  # largest on top
        ax.barh(range(len(order)), shown[order], color="tab:blue")
        for y, i in enumerate(order):
            if not np.isfinite(value[i]):
                ax.text(0.0, y, " n/a", va="center", fontsize=8, color="0.4")
        ax.set_yticks(range(len(order)))
        ax.set_yticklabels([o["parameters"][i] for i in order], fontsize=8)
        ax.set_xlabel("normalised mu* [-]", fontsize=9)
        ax.set_title(label(output, o["unit"]), fontsize=10)
        ax.tick_params(axis="x", labelsize=8)
        ax.grid(axis="x", alpha=0.3)
    suptitle(fig, "Morris screening: mu* per unit of u over the output scale")
    fig.savefig(out, dpi=90)
    plt.close(fig)


def plot_morris(morris, out):
    fig, axes = panel_grid(len(morris), 3, (3.4, 2.6), (0.95, 0.55, 0.6, 0.45))
    for ax, (output, o) in zip(axes, morris.items()):
        mu_star = np.array(o["mu_star"], float)
        sigma = np.array(o["sigma"], float)
        ok = np.isfinite(mu_star) & np.isfinite(sigma)
        ax.scatter(mu_star[ok], sigma[ok], color="tab:red", zorder=3)
        for n, i in enumerate(np.flatnonzero(ok)):  # staggered so that close points stay legible
            ax.annotate(o["parameters"][i], (mu_star[i], sigma[i]), fontsize=7,
                        textcoords="offset points", xytext=(4, 3 + 8 * (n % 3)))
        top = max([1e-300] + list(mu_star[ok]) + list(sigma[ok]))
        ax.plot([0.0, top * 1.1], [0.0, top * 1.1], ls="--", color="0.6", lw=0.8, label="sigma = mu*")
        ax.set_xlim(left=0.0, right=top * 1.15)
        ax.set_ylim(bottom=0.0, top=top * 1.15)
        ax.set_xlabel(f"mu* [{o['unit']} per unit of u]", fontsize=9)
        ax.set_ylabel(f"sigma [{o['unit']} per unit of u]", fontsize=9)
        ax.set_title(label(output, o["unit"]), fontsize=10)
        ax.tick_params(labelsize=8)
        ax.legend(fontsize=7, loc="upper left")
        ax.grid(alpha=0.3)
    suptitle(fig, "Morris elementary effects: mean |EE| against their standard deviation")
    fig.savefig(out, dpi=90)
    plt.close(fig)


def plot_oat(params, outputs, out):
    rows, cols = len(outputs), len(params)
    fig, axes = panel_grid(rows * cols, cols, (2.5, 1.8), (0.95, 0.5, 0.2, 0.3))
    for c, (name, p) in enumerate(params.items()):
        x = np.array(p["value"], float)
        ok = np.array(p["ok"], bool)
        finite = x[np.isfinite(x)]
        log_x = finite.size > 0 and finite.min() > 0 and finite.max() > 10.0 * finite.min()
        for r, (output, unit) in enumerate(outputs):
            ax = axes[r * cols + c]
            y = np.array(p["y"][r], float)
            good = ok & np.isfinite(y) & np.isfinite(x)
            ax.plot(x[good], y[good], "o-", ms=3, color="tab:green")
            ax.ticklabel_format(axis="y", useOffset=False)
            failed = int(np.count_nonzero(~good))
            if failed:
                ax.text(0.02, 0.95, f"{failed} failed", transform=ax.transAxes, fontsize=7,
                        va="top", color="tab:red")
            if log_x:
                ax.set_xscale("log")
            ax.grid(alpha=0.3)
            ax.set_xlabel(label(name, p["unit"]), fontsize=8)
            ax.set_ylabel(label(output, unit), fontsize=8)
            ax.tick_params(labelsize=7)
    suptitle(fig, "One-at-a-time sweeps around the centre")
    fig.savefig(out, dpi=90)
    plt.close(fig)


def plot_identifiability(entries, out):
    names = [e[0] for e in entries]
    width = np.array([e[1] for e in entries], float)
    finite = width[np.isfinite(width) & (width > 0)]
    right = max([1.0, CONSTRAINED_HALF_WIDTH * 4] + list(finite * 2))
    left = min([CONSTRAINED_HALF_WIDTH / 4] + list(finite / 2))
    fig, (ax,) = panel_grid(1, 1, (4.0, 0.35 * len(entries) + 0.2),
                            (label_width(names) + 0.25, 0.55, 0.25, 0.1))
    for y, (name, w, constrained) in enumerate(entries):
        if np.isfinite(w) and w > 0:
            ax.barh(y, w - left, left=left, color="tab:blue" if constrained else "tab:orange")
        elif not np.isfinite(w):
            ax.barh(y, right - left, left=left, color="none", edgecolor="tab:red", hatch="//")
            ax.text(left * 1.1, y, "unbounded (null space)", va="center", fontsize=8)
    ax.axvline(CONSTRAINED_HALF_WIDTH, color="k", ls="--", lw=0.8, label="constrained below 0.25")
    ax.set_xscale("log")
    ax.set_xlim(left, right)
    ax.set_yticks(range(len(entries)))
    ax.set_yticklabels(names, fontsize=8)
    ax.tick_params(axis="x", labelsize=8)
    ax.set_xlabel("1-sigma half-width [unit-cube units, -]", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    suptitle(fig, "Identifiability of the parameters by the targets")
    fig.savefig(out, dpi=90)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("dir", help="folder with morris.csv and/or oat.csv")
    parser.add_argument("--quiet", action="store_true", help="do not print the written paths")
    args = parser.parse_args(argv)
    written = []
    try:
        morris_csv = os.path.join(args.dir, "morris.csv")
        oat_csv = os.path.join(args.dir, "oat.csv")
        ident_csv = os.path.join(args.dir, "identifiability.csv")
        if not os.path.exists(morris_csv) and not os.path.exists(oat_csv):
            raise InputError(f"{args.dir}: neither morris.csv nor oat.csv")
        if os.path.exists(morris_csv):
            morris = read_morris(morris_csv)
            written.append(os.path.join(args.dir, "tornado.png"))
            plot_tornado(morris, written[-1])
            written.append(os.path.join(args.dir, "morris.png"))
            plot_morris(morris, written[-1])
        if os.path.exists(oat_csv):
            params, outputs = read_oat(oat_csv)
            written.append(os.path.join(args.dir, "oat.png"))
            plot_oat(params, outputs, written[-1])
        if os.path.exists(ident_csv):
            written.append(os.path.join(args.dir, "identifiability.png"))
            plot_identifiability(read_identifiability(ident_csv), written[-1])
    except InputError as e:
        print(f"plot_sensitivity.py: {e}", file=sys.stderr)
        return 2
    if not args.quiet:
        for path in written:
            print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
