#!/usr/bin/env python3
"""Summarise a bench.csv written by lammps_comparison.sh.

    /usr/bin/python3 reports/bench/summarize.py reports/bench/runs/<date>/bench.csv

Prints medians of particle-steps per second and two ratios: the ratio of the medians, and the
median of the per-repeat ratios (each repeat runs LAMMPS and demcal back to back, so the
paired ratio is the less noisy one on a shared machine), with the range of the paired ratios.
"""
import csv
import statistics
import sys

rows = list(csv.DictReader(open(sys.argv[1])))


def values(code, variant, th):
    return {r["repeat"]: float(r["particle_steps_per_second"]) for r in rows
            if r["code"] == code and r["variant"] == variant and r["threads"] == str(th)}


def med(code, variant, th):
    return statistics.median(values(code, variant, th).values())


def paired(code_a, var_a, code_b, var_b, th):
    a, b = values(code_a, var_a, th), values(code_b, var_b, th)
    ratios = [a[k] / b[k] for k in a if k in b]
    return statistics.median(ratios), min(ratios), max(ratios)


print("particle-steps per second (psps), medians over repeats")
print("| variant | threads | LAMMPS | demcal | ratio of medians | median paired ratio (range) |")
print("|---|---|---|---|---|---|")
for variant in ("settle", "compress"):
    for th in (1, 2):
        l, d = med("lammps", variant, th), med("demcal", variant, th)
        m, lo, hi = paired("demcal", variant, "lammps", variant, th)
        print(f"| {variant} | {th} | {l:.3g} | {d:.3g} | {d / l:.2f} | {m:.2f} ({lo:.2f}-{hi:.2f}) |")
print()
print("| model variant | threads | demcal compress (unbonded) | demcal variant | cost / unbonded = psps unbonded / psps variant, paired (range) |")
print("|---|---|---|---|---|")
names = {"bonded": "contact bonds (every contact of the dense pile bonded)",
         "bonded_parallel": "parallel bonds (the same pile)",
         "compress_rolling": "rolling resistance (compress, rolling_friction 0.1)"}
for v, label in names.items():
    for th in (1, 2):
        if not values("demcal", v, th):
            continue
        u, b = med("demcal", "compress", th), med("demcal", v, th)
        m, lo, hi = paired("demcal", "compress", "demcal", v, th)
        print(f"| {label} | {th} | {u:.3g} | {b:.3g} | {m:.2f} ({lo:.2f}-{hi:.2f}) |")
print()
print("| compress without (1 thread) | demcal psps | / full model, paired (range) |")
print("|---|---|---|")
for f in ("norotation", "nodashpot", "bare"):
    m, lo, hi = paired("demcal", "compress_" + f, "demcal", "compress", 1)
    print(f"| {f} | {med('demcal', 'compress_' + f, 1):.3g} | {m:.2f} ({lo:.2f}-{hi:.2f}) |")
print(f"(raw figures in {sys.argv[1]})")
