#!/usr/bin/env python3
"""The cost of driving demcal from Python (docs/python.md) against the command, same scene.

    PYTHONPATH=build/python /usr/bin/python3 reports/bench/python_overhead.py [REPEATS] [STEPS]

Per repeat, alternately on data/bench/compress.toml at 1 thread: `demcal run --steps STEPS`
(its stepping time, the sum of step_time_by_pass_s), then from Python World.step(STEPS) in one
call, a loop of STEPS calls of World.step(), and that loop reading World.positions after each
step. Prints each time and its ratio to the command's; the median ratios at the end.
`DEMCAL=/path/to/demcal` chooses the command (default build/apps/demcal).
"""
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import demcal

root = pathlib.Path(__file__).resolve().parents[2]
command = os.environ.get("DEMCAL", str(root / "build/apps/demcal"))
repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
steps = int(sys.argv[2]) if len(sys.argv) > 2 else 3000
scene_file = root / "data/bench/compress.toml"
scene = demcal.load_scene(scene_file)


def timed(run):
    world = scene.world(threads=1)
    t0 = time.perf_counter()
    run(world)
    return time.perf_counter() - t0


def loop(world, read=False):
    for _ in range(steps):
        world.step()
        if read:
            world.positions


ratios = {"step(n)": [], "loop": [], "loop+positions": []}
with tempfile.TemporaryDirectory() as out:
    for rep in range(repeats):
        subprocess.run([command, "run", str(scene_file), "--threads", "1", "--steps", str(steps),
                        "--quiet", "--out", out], check=True, capture_output=True)
        t_cli = sum(json.load(open(pathlib.Path(out) / "summary.json"))["step_time_by_pass_s"].values())
        t = {"step(n)": timed(lambda w: w.step(steps)),
             "loop": timed(loop),
             "loop+positions": timed(lambda w: loop(w, read=True))}
        print(f"repeat {rep}: {scene.num_particles} discs, {steps} steps; command {t_cli:.3f} s; " +
              "; ".join(f"{k} {v:.3f} s ({v / t_cli:.3f})" for k, v in t.items()))
        for k, v in t.items():
            ratios[k].append(v / t_cli)
print("median time / command's: " + ", ".join(f"{k} {statistics.median(v):.3f}" for k, v in ratios.items()))
