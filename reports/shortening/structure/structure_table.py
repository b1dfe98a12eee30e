#!/usr/bin/env python3
"""The structure study's measures (README.md here), for ensembles of shortening runs against the
paper's own run.

For every member (a run folder with analysis/ and snapshots/, as `demcal shortening` writes it;
an ensemble folder's perturbation_<k>/ or seed_<s>/ members) and for the paper's snapshots:
  - outline: height and width per km (analysis/wedge.csv) against the paper's; the km in which
    the height is within 5 % and the width within 1 km of the paper's;
  - principal forward thrusts (analysis/faults.csv, principal = 1; demcal's fault tracking): the
    number, onsets [km], dips at their peak [deg], spacing (distance in x between the centroids
    of consecutive thrusts at their onsets, measured from the moving wall) [km];
  - the paper's four thrusts: how many of the onsets 1, 4, 9, 16 km a member matches within 1 km
    (one thrust per onset, nearest first), and a structure score: matched minus the principal
    forward thrusts left unmatched (4 for the paper's four; a run with eight thrusts, four of
    them at the paper's onsets, scores 0);
  - offset of the marker layers across each principal forward thrust: the fault's line at its
    onset (the onset km's row of fault_activity.csv: centroid, dip, length; the longest band if
    several carry its label) splits the marker-layer particles within 0.2-1.5 km of it (and
    along its length) into hanging wall and footwall; the same particles `HORIZON` km later
    (order alignment of the two snapshots, radius and colour checked) give the offset: the
    hanging wall's median displacement up the fault's dip minus the footwall's [km]. A discrete
    thrust carries a large part of those km as offset; a fold or a distributed band little.
    On the undeformed model (a fault line anywhere, 0 -> 1 km) the measure reads 0 +- the noise
    quoted in the README.

Units: km and deg, as the snapshots and analysis tables. Writes OUT/structure_members.csv (one
row per member), OUT/structure_thrusts.csv (one row per principal forward thrust),
OUT/structure_outline.csv (height, width and active forward and back faults per member and km,
the paper's beside; faults from analysis/fault_onsets.csv) and
OUT/structure_variants.csv (mean and sample sd per variant), and prints a Markdown table.

  structure_table.py --paper ANALYSIS_DIR --paper-snapshots DIR --out OUT NAME=DIR [NAME=DIR ...]
  structure_table.py --self-test      (the measures on synthetic cases with known answers)
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from figure_tables import InputError, read_table  # noqa: E402

PAPER_ONSETS = (1.0, 4.0, 9.0, 16.0)   # km, the paper's F1..F4 (reports/shortening/README.md)
MARKER_COLOURS = (6, 9, 1, 7)          # the marker layers, 0.7-1.0 ... 3.7-4.0 km at the start
HEIGHT_TOLERANCE = 0.05                # relative
WIDTH_TOLERANCE = 1.0                  # km
ONSET_TOLERANCE = 1.0                  # km
NEAR, FAR = 0.2, 1.5                   # km, the window on each side of a fault
MIN_POINTS = 10                        # marker particles per side
HORIZON = 3.0                          # km of shortening over which a thrust's offset is taken
DISCRETE_OFFSET = 1.5                  # km: a thrust that took at least half of the HORIZON


def wedge_by_km(analysis, snapshots=None):
    """{km: (height, width, wall x)} of the snapshots at whole km (and {km: snapshot file})."""
    t = read_table(os.path.join(analysis, "wedge.csv"),
                   ("shortening[km]", "height[km]", "width[km]", "wall_x[km]"), ("status", "snapshot"))
    out, files = {}, {}
    for s, h, w, x, st, f in zip(t["shortening[km]"], t["height[km]"], t["width[km]"], t["wall_x[km]"],
                                 t["status"], t["snapshot"]):
        k = round(s)
        if abs(s - k) < 0.01 and st == "ok":
            out[k] = (h, w, x)
            files[k] = f
    return (out, files) if snapshots else out


def read_snapshot(path):
    """x, y, r [km] and colour of a paper-format snapshot."""
    a = np.loadtxt(path, ndmin=2)
    if a.shape[1] < 4:
        raise InputError(f"{path}: expected columns x y r colour")
    return a[:, 0], a[:, 1], a[:, 2], a[:, 3].astype(int)


def align(a, b):
    """Index pairs (i in A, j in B) of the same particles, by file order with lines left out of
    B (particles lost) or of A: radius and colour must agree for the pair and the next 4."""
    ra, ca, rb, cb = a[2], a[3], b[2], b[3]
    na, nb = len(ra), len(rb)

    def same(i, j, run=5):
        for k in range(run):
            if i + k >= na or j + k >= nb:
                return True
            if abs(ra[i + k] - rb[j + k]) > 1e-6 or ca[i + k] != cb[j + k]:
                return False
        return True
    pairs, i, j = [], 0, 0
    while i < na and j < nb:
        if same(i, j):
            pairs.append((i, j))
            i += 1
            j += 1
            continue
        for skip in range(1, 8):
            hit = next(((i + sa, j + skip - sa) for sa in range(skip, -1, -1) if same(i + sa, j + skip - sa)), None)
            if hit:
                i, j = hit
                break
        else:
            i += 1  # lost: drop A's line
    return np.array(pairs, dtype=int).reshape(-1, 2)


def thrust_offset(a, b, c, dip_deg, direction, length):
    """Offset [km] across the fault line (c, dip, length) of the marker particles between
    snapshots a and b, or None when a side holds too few particles."""
    xa, ya, ra, ca = a
    pairs = align(a, b)
    ia, ib = pairs[:, 0], pairs[:, 1]
    dip = math.radians(dip_deg)
    sign = 1.0 if direction == "left" else -1.0
    u = np.array([sign * math.cos(dip), math.sin(dip)])   # up the dip
    n = np.array([-u[1], u[0]]) * sign                     # upwards normal: towards the hanging wall
    if n[1] < 0:
        n = -n
    rel = np.stack([xa[ia] - c[0], ya[ia] - c[1]], axis=1)
    along, normal = rel @ u, rel @ n
    marker = np.isin(ca[ia], MARKER_COLOURS)
    window = marker & (np.abs(along) <= 0.5 * length + 0.5)
    disp = np.stack([b[0][ib] - xa[ia], b[1][ib] - ya[ia]], axis=1) @ u
    hw = window & (normal >= NEAR) & (normal <= FAR)
    fw = window & (normal <= -NEAR) & (normal >= -FAR)
    if hw.sum() < MIN_POINTS or fw.sum() < MIN_POINTS:
        return None
    return float(np.median(disp[hw]) - np.median(disp[fw]))


def match_onsets(onsets, paper=PAPER_ONSETS, tolerance=ONSET_TOLERANCE):
    """How many paper onsets have a thrust within `tolerance` km, one thrust each, nearest first."""
    pairs = sorted((abs(o - p), i, j) for i, o in enumerate(onsets) for j, p in enumerate(paper))
    used_i, used_j, matched = set(), set(), 0
    for d, i, j in pairs:
        if i in used_i or j in used_j or d > tolerance:
            continue
        used_i.add(i)
        used_j.add(j)
        matched += 1
    return matched


def self_test():
    """Checks the measures on synthetic cases with known answers; exit status 1 on a failure."""
    failures = []
    # A grid of grains in km, the four marker layers by height, a thrust through (10, 2.5) dipping
    # 30 deg towards the wall; the second state moves its hanging wall 1 km up the dip.
    xs, ys = np.meshgrid(np.arange(0.05, 20.0, 0.12), np.arange(0.05, 5.0, 0.12))
    x, y = xs.ravel(), ys.ravel()
    colour = np.full(x.shape, 4)
    for c, bottom in zip(MARKER_COLOURS, (0.7, 1.7, 2.7, 3.7)):
        colour[(y >= bottom) & (y < bottom + 0.3)] = c
    r = np.where(np.arange(len(x)) % 2 == 0, 0.06, 0.08)
    dip = math.radians(30.0)
    u = np.array([math.cos(dip), math.sin(dip)])
    above = (y - 2.5) > (x - 10.0) * math.tan(dip)
    for slip in (1.0, 0.0, 2.5):
        a = (x, y, r, colour)
        b = (x + above * slip * u[0], y + above * slip * u[1], r, colour)
        got = thrust_offset(a, b, (10.0, 2.5), 30.0, "left", 5.0)
        if got is None or abs(got - slip) > 1e-9:
            failures.append(f"offset of a {slip} km slip read as {got}")
    # One line lost in the second state: the order alignment still pairs the rest.
    keep = np.ones(len(x), bool)
    keep[1234] = False
    b = tuple(v[keep] for v in (x + above * u[0], y + above * u[1], r, colour))
    got = thrust_offset((x, y, r, colour), b, (10.0, 2.5), 30.0, "left", 5.0)
    if got is None or abs(got - 1.0) > 1e-9:
        failures.append(f"offset with a lost particle read as {got}")
    for onsets, want in (((1, 4, 9, 16), 4), ((1, 4, 9, 16, 12), 4), ((2, 2, 3, 13), 2), ((6, 12), 0),
                         ((0.5, 3.5), 2)):
        if match_onsets(list(onsets)) != want:
            failures.append(f"onsets {onsets}: {match_onsets(list(onsets))} matched, expected {want}")
    for f in failures:
        print("structure_table.py self-test:", f)
    print("structure_table.py self-test:", "FAILED" if failures else "ok")
    return 1 if failures else 0


def member_measures(name, member, analysis, snaps, paper_wedge):
    """The measures of one series: its analysis folder and its snapshot folder."""
    wedge, snap_of = wedge_by_km(analysis, snapshots=True)
    f = read_table(os.path.join(analysis, "faults.csv"),
                   ("principal", "onset_shortening[km]", "last_active_shortening[km]", "dip[deg]",
                    "peak_shortening[km]"),
                   ("label", "sense", "onset_snapshot"))
    act = read_table(os.path.join(analysis, "fault_activity.csv"),
                     ("shortening[km]", "dip[deg]", "centroid_x[km]", "centroid_y[km]", "length[km]"),
                     ("label", "dip_direction", "snapshot"))
    thrusts = []
    for k in range(len(f["label"])):
        if f["principal"][k] != 1 or f["sense"][k] != "forward":
            continue
        label = f["label"][k]
        rows = [i for i, l in enumerate(act["label"]) if l == label]
        onset = f["onset_shortening[km]"][k]
        first = min(rows, key=lambda i: act["shortening[km]"][i])
        at_onset = [i for i in rows if abs(act["shortening[km]"][i] - act["shortening[km]"][first]) < 0.01]
        line = max(at_onset, key=lambda i: act["length[km]"][i])
        s_on = round(act["shortening[km]"][first])
        wall_on = wedge.get(s_on, (0.0, 0.0, float(s_on)))[2]
        thr = {"variant": name, "member": member, "label": label, "onset_km": onset,
               "last_active_km": f["last_active_shortening[km]"][k], "dip_deg": f["dip[deg]"][k],
               "x_from_wall_km": act["centroid_x[km]"][line] - wall_on, "offset_km": None}
        s_end = min(s_on + HORIZON, max(wedge))
        if s_end > s_on and s_on in snap_of and round(s_end) in snap_of:
            a = read_snapshot(os.path.join(snaps, snap_of[s_on]))
            b = read_snapshot(os.path.join(snaps, snap_of[round(s_end)]))
            thr["offset_km"] = thrust_offset(a, b, (act["centroid_x[km]"][line], act["centroid_y[km]"][line]),
                                             act["dip[deg]"][line], act["dip_direction"][line],
                                             act["length[km]"][line])
        thrusts.append(thr)
    thrusts.sort(key=lambda t: (t["onset_km"], t["x_from_wall_km"]))
    onsets = [t["onset_km"] for t in thrusts]
    matched = match_onsets(onsets)
    xs = [t["x_from_wall_km"] for t in thrusts]
    spacing = [b - a for a, b in zip(xs, xs[1:])]
    offsets = [t["offset_km"] for t in thrusts if t["offset_km"] is not None]
    km = sorted(k for k in paper_wedge if k >= 1 and k in wedge)
    dh = [wedge[k][0] - paper_wedge[k][0] for k in km]
    dw = [wedge[k][1] - paper_wedge[k][1] for k in km]
    ok = [k for k in km if abs(wedge[k][0] - paper_wedge[k][0]) <= HEIGHT_TOLERANCE * paper_wedge[k][0]
          and abs(wedge[k][1] - paper_wedge[k][1]) <= WIDTH_TOLERANCE]
    last_km = max(km) if km else 0
    row = {
        "variant": name, "member": member,
        "km_compared": len(km), "km_outline_ok": len(ok),
        "mean_abs_dh_km": float(np.mean(np.abs(dh))) if dh else math.nan,
        "mean_abs_dw_km": float(np.mean(np.abs(dw))) if dw else math.nan,
        "height_20km": wedge.get(last_km, (math.nan,))[0], "width_20km": wedge.get(last_km, (0, math.nan))[1],
        "forward_thrusts": len(thrusts),
        "onsets_km": " ".join(f"{o:g}" for o in onsets),
        "dips_deg": " ".join(f"{t['dip_deg']:.0f}" for t in thrusts),
        "paper_onsets_matched": matched,
        "structure_score": matched - (len(thrusts) - matched),
        "mean_spacing_km": float(np.mean(spacing)) if spacing else math.nan,
        "discrete_thrusts": sum(1 for o in offsets if o >= DISCRETE_OFFSET),
        "mean_offset_km": float(np.mean(offsets)) if offsets else math.nan,
        "goal_met": int(len(ok) == len(km) and matched == 4 and len(thrusts) == 4),
    }
    fo = read_table(os.path.join(analysis, "fault_onsets.csv"), ("shortening[km]", "active_forward[-]",
                                                                   "active_back[-]"))
    active = {round(k): (f, b) for k, f, b in zip(fo["shortening[km]"], fo["active_forward[-]"],
                                                  fo["active_back[-]"])}
    row["_outline"] = [{"variant": name, "member": member, "shortening_km": k, "height_km": wedge[k][0],
                        "width_km": wedge[k][1], "paper_height_km": paper_wedge[k][0],
                        "paper_width_km": paper_wedge[k][1],
                        "active_forward": int(active.get(k, (0, 0))[0]),
                        "active_back": int(active.get(k, (0, 0))[1])} for k in km]
    return row, thrusts


def members_of(folder):
    if os.path.isdir(os.path.join(folder, "analysis")):
        return [("run", folder)]
    out = []
    for d in sorted(os.listdir(folder)):
        p = os.path.join(folder, d)
        if (d.startswith("perturbation_") or d.startswith("seed_")) and os.path.isdir(os.path.join(p, "analysis")):
            out.append((d, p))
    if not out:
        raise InputError(f"{folder}: no run (analysis/) and no ensemble members in it")
    return out


def write_csv(path, rows, columns):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([(f"{r[c]:.6g}" if isinstance(r[c], float) else r[c]) for c in columns])


MEMBER_COLUMNS = ["variant", "member", "km_compared", "km_outline_ok", "mean_abs_dh_km", "mean_abs_dw_km",
                  "height_20km", "width_20km", "forward_thrusts", "onsets_km", "dips_deg",
                  "paper_onsets_matched", "structure_score", "mean_spacing_km", "discrete_thrusts", "mean_offset_km", "goal_met"]
NUMERIC = ["km_outline_ok", "mean_abs_dh_km", "mean_abs_dw_km", "height_20km", "width_20km",
           "forward_thrusts", "paper_onsets_matched", "structure_score", "mean_spacing_km", "discrete_thrusts", "mean_offset_km"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--paper", help="analysis folder of the paper's snapshots")
    ap.add_argument("--paper-snapshots", help="the paper's snapshot folder")
    ap.add_argument("--out")
    ap.add_argument("--self-test", action="store_true", help="check the measures on synthetic cases")
    ap.add_argument("runs", nargs="*", help="NAME=FOLDER (a run or an ensemble)")
    a = ap.parse_args()
    if a.self_test:
        sys.exit(self_test())
    if not (a.paper and a.paper_snapshots and a.out and a.runs):
        ap.error("--paper, --paper-snapshots, --out and at least one NAME=FOLDER are required")
    try:
        paper_wedge = wedge_by_km(a.paper)
        os.makedirs(a.out, exist_ok=True)
        pr, pt = member_measures("paper", "paper", a.paper, a.paper_snapshots, paper_wedge)
        rows, thrusts = [pr], list(pt)
        for spec in a.runs:
            if "=" not in spec:
                raise InputError(f"{spec}: expected NAME=FOLDER")
            name, folder = spec.split("=", 1)
            for member, path in members_of(folder):
                r, t = member_measures(name, member, os.path.join(path, "analysis"),
                                       os.path.join(path, "snapshots"), paper_wedge)
                rows.append(r)
                thrusts += t
    except InputError as e:
        sys.exit(f"structure_table.py: {e}")
    write_csv(os.path.join(a.out, "structure_members.csv"), rows, MEMBER_COLUMNS)
    write_csv(os.path.join(a.out, "structure_outline.csv"), [o for r in rows for o in r["_outline"]],
              ["variant", "member", "shortening_km", "height_km", "width_km", "paper_height_km",
               "paper_width_km", "active_forward", "active_back"])
    write_csv(os.path.join(a.out, "structure_thrusts.csv"), thrusts,
              ["variant", "member", "label", "onset_km", "last_active_km", "dip_deg", "x_from_wall_km",
               "offset_km"])
    # Per variant: mean and sample sd.
    variants = []
    for name in dict.fromkeys(r["variant"] for r in rows):
        rs = [r for r in rows if r["variant"] == name]
        v = {"variant": name, "members": len(rs), "goal_met": sum(r["goal_met"] for r in rs)}
        for c in NUMERIC:
            vals = np.array([r[c] for r in rs if r[c] == r[c]], dtype=float)
            v[c] = float(vals.mean()) if len(vals) else math.nan
            v[c + "_sd"] = float(vals.std(ddof=1)) if len(vals) > 1 else math.nan
        variants.append(v)
    cols = ["variant", "members", "goal_met"] + [x for c in NUMERIC for x in (c, c + "_sd")]
    write_csv(os.path.join(a.out, "structure_variants.csv"), variants, cols)

    def pm(v, c, f="{:.2f}"):
        m, s = v[c], v[c + "_sd"]
        if m != m:
            return "-"
        return f.format(m) + ("" if s != s else " +- " + f.format(s))
    print("| variant | members | km outline ok (of 20) | mean abs dh [km] | mean abs dw [km] | height 20 km | "
          "width 20 km | forward thrusts | paper onsets matched (of 4) | structure score (4 = the paper's) | discrete (offset >= 1.5 km of 3) | "
          "mean offset [km] | goal met |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for v in variants:
        print(f"| {v['variant']} | {v['members']} | {pm(v, 'km_outline_ok', '{:.1f}')} | {pm(v, 'mean_abs_dh_km')} | "
              f"{pm(v, 'mean_abs_dw_km')} | {pm(v, 'height_20km')} | {pm(v, 'width_20km')} | "
              f"{pm(v, 'forward_thrusts', '{:.1f}')} | {pm(v, 'paper_onsets_matched', '{:.1f}')} | {pm(v, 'structure_score', '{:.1f}')} | "
              f"{pm(v, 'discrete_thrusts', '{:.1f}')} | {pm(v, 'mean_offset_km')} | {v['goal_met']} |")


if __name__ == "__main__":
    main()
