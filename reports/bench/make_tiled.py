#!/usr/bin/env python3
"""The compress workload of ../shared/bench/lammps tiled side by side: a benchmark scene of
K x 20,000 discs for the scaling study (reports/bench/scaling.sh).

    make_tiled.py TILES OUT_DIR [--steps N] [--shared DIR]

Writes OUT_DIR/compress_x{TILES}.txt (the particles: id type radius x y vx vy, SI units, as
dense.txt) and OUT_DIR/compress_x{TILES}.toml (the scene). Tile k is dense.txt shifted by
k x 0.2 m in x (the box width), so the piles stand side by side in one box 0.2 K m wide,
with the walls at x = 0 and x = 0.2 K m, the floor, and one lid over all of them moving down
at 0.02 m/s; material, time step and skin as data/bench/compress.toml. Particle ids run
tile by tile, so the file order is the tiles' order (the world sorts its particles in space
at the start anyway).
"""
import argparse
import os
import sys

BOX_WIDTH = 0.2  # [m], the width of one tile (the walls of dense.txt)


def read_ytop(shared):
    """YTOP [m] of the lid from dense_params.sh (a shell file of NAME=value lines)."""
    path = os.path.join(shared, "bench", "lammps", "dense_params.sh")
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith("YTOP="):
                return float(line.split("=", 1)[1])
    sys.exit(f"{path}: no YTOP= line")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("tiles", type=int)
    ap.add_argument("out_dir")
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--shared", default=os.environ.get("DEMCAL_SHARED_DIR",
                                                       os.path.join(here, "..", "..", "..", "shared")))
    a = ap.parse_args()
    if a.tiles < 1:
        sys.exit("TILES must be >= 1")
    src = os.path.join(a.shared, "bench", "lammps", "dense.txt")
    rows = []
    with open(src) as f:
        for line in f:
            s = line.split()
            if not s or s[0].startswith("#"):
                continue
            if len(s) != 7:
                sys.exit(f"{src}: expected 7 columns (id type radius x y vx vy), got {len(s)}")
            rows.append(s)
    os.makedirs(a.out_dir, exist_ok=True)
    name = f"compress_x{a.tiles}"
    txt = os.path.join(a.out_dir, name + ".txt")
    n = 0
    with open(txt, "w") as f:
        for k in range(a.tiles):
            dx = k * BOX_WIDTH
            for s in rows:
                n += 1
                f.write(f"{n} {s[1]} {s[2]} {float(s[3]) + dx:.17g} {s[4]} {s[5]} {s[6]}\n")
    width = a.tiles * BOX_WIDTH
    ytop = read_ytop(a.shared)
    scene = f"""# The compress workload tiled {a.tiles} times side by side ({n} discs), written by
# reports/bench/make_tiled.py; constants as data/bench/compress.toml.
[simulation]
mass_model = "sphere"
dt = 1.0e-5
steps = {a.steps}
gravity = [0.0, -9.81]
skin = 3.0e-4

[[material]]
name = "grain"
contact = "hertz_mindlin"
shear_modulus = 3.846153846e6
poisson_ratio = 0.3
density = 2500.0
friction = 0.3
damping = "none"
restitution = 0.8

[[particles]]
file = "{name}.txt"
format = "columns"
columns = ["id", "type", "r", "x", "y", "vx", "vy"]
material = "grain"

[[wall]]
name = "left"
p1 = [0.0, -0.05]
p2 = [0.0, 1.0]
material = "grain"

[[wall]]
name = "right"
p1 = [{width:.17g}, -0.05]
p2 = [{width:.17g}, 1.0]
material = "grain"

[[wall]]
name = "floor"
p1 = [-0.05, 0.0]
p2 = [{width + 0.05:.17g}, 0.0]
material = "grain"

[[wall]]
name = "lid"
p1 = [-0.05, {ytop:.17g}]
p2 = [{width + 0.05:.17g}, {ytop:.17g}]
material = "grain"
velocity = [0.0, -0.02]

[output]
dir = "out/{name}"
every = {a.steps}
snapshot_every = 0
vtk = false
"""
    with open(os.path.join(a.out_dir, name + ".toml"), "w") as f:
        f.write(scene)
    print(os.path.join(a.out_dir, name + ".toml"))


if __name__ == "__main__":
    main()
