#!/usr/bin/env python3
"""Writes the sandbox files of the structure study (variants/*.toml) from the paper's
data/shortening/li2022.toml: each is that file with the keys of one variant changed, and lean
outputs (no VTK, stress, bond states or particle CSV: the study reads the snapshots, wedge and
fault tables). Run from anywhere; rewrites the files (they are kept in the repository so that a
reader can run one by hand)."""
import pathlib
import re

HERE = pathlib.Path(__file__).resolve().parent
BASE = HERE.parents[2] / "data" / "shortening" / "li2022.toml"

# name: (what changes, {table: {key: toml value}})
VARIANTS = {
    "sandbox_base": ("nothing (the paper's case as read, lean outputs)", {}),
    "sandbox_viscous": ("damping: viscous v <- v (1 - beta), beta = 0.01, in the shortening "
                        "(the brief: an earlier version of the set-up)",
                        {"shortening": {"damping": '"viscous"', "damping_coefficient": "0.01"}}),
    "sandbox_local02": ("damping: local alpha = 0.2 in the shortening (half the paper's)",
                        {"shortening": {"damping": '"local"', "damping_coefficient": "0.2"}}),
    "sandbox_dt0025": ("time step 0.025 s in the shortening (half the paper's; 0.05 m per step)",
                       {"shortening": {"dt": "0.025"}}),
    "sandbox_viscous_dt0025": ("damping viscous beta = 0.01 and the time step 0.025 s in the shortening "
                              "(a pair: viscous damping alone is unstable at 0.05 s)",
                              {"shortening": {"damping": '"viscous"', "damping_coefficient": "0.01",
                                              "dt": "0.025"}}),
    "sandbox_local02_dt0025": ("damping local alpha = 0.2 and the time step 0.025 s in the shortening "
                              "(a pair: alpha = 0.2 alone is unstable at 0.05 s)",
                              {"shortening": {"damping": '"local"', "damping_coefficient": "0.2",
                                              "dt": "0.025"}}),
    "sandbox_wall_counts": ("wall rows: the paper's counts, 749 bottom and 92 per side, spread "
                            "evenly over the spans (gaps 0.11 m and 2.6 m)",
                            {"walls": {"bottom_count": "749", "side_count": "92"}}),
}


def write(name, what, changes):
    text = BASE.read_text()
    text = re.sub(r'material = "\.\./materials/', 'material = "../../../../data/materials/', text)
    text = re.sub(r'\ndir = .*\n', '\ndir = "../../../../out/structure/' + name + '"\n', text)
    changes = dict(changes)
    changes.setdefault("output", {})
    changes["output"].update({"vtk": "false", "stress": "false", "bond_states": "false",
                              "particles_csv": "false"})
    for table, keys in changes.items():
        m = re.search(r'^\[' + table + r'\]\n', text, re.M)
        assert m, table
        start = m.end()
        nxt = re.search(r'^\[', text[start:], re.M)
        end = start + nxt.start() if nxt else len(text)
        body = text[start:end]
        for key, value in keys.items():
            line = f"{key} = {value}"
            pat = re.compile(r'^' + key + r' *=.*$', re.M)
            if pat.search(body):
                body = pat.sub(lambda _: line + "   # structure study", body, count=1)
            else:
                body = line + "   # structure study\n" + body
        text = text[:start] + body + text[end:]
    head = ("# Structure study (reports/shortening/structure/README.md): data/shortening/li2022.toml\n"
            f"# with {what}.\n# Written by make_variants.py; do not edit by hand.\n")
    (HERE / "variants" / (name + ".toml")).write_text(head + text)


for n, (w, c) in VARIANTS.items():
    write(n, w, c)
