"""demcal.Scene and demcal.World against `demcal run` on small scenes: the same files, the
same bits."""
import csv
import filecmp
import json

import numpy as np
import pytest

import demcal

# Output files that hold wall-clock times (never part of a result).
TIMED = {"summary.json"}


def compare_folders(a, b):
    names = sorted(p.name for p in a.iterdir())
    assert names == sorted(p.name for p in b.iterdir())
    for name in names:
        if name in TIMED:
            continue
        if name == "resolved_scene.json":
            # Holds the output folder's path.
            ta = (a / name).read_text().replace(str(a), "OUT")
            tb = (b / name).read_text().replace(str(b), "OUT")
            assert ta == tb, name
            continue
        assert filecmp.cmp(a / name, b / name, shallow=False), name


@pytest.mark.parametrize("scene_file", ["data/scenes/two_discs.toml", "data/scenes/bonded_beam.toml"])
def test_run_writes_what_the_command_writes(source, tmp_path, demcal_command, scene_file):
    demcal_command("run", source / scene_file, "--out", tmp_path / "cli", "--quiet")
    summary = demcal.load_scene(source / scene_file).run(out=tmp_path / "py")
    assert summary["termination"] == "completed"
    compare_folders(tmp_path / "cli", tmp_path / "py")


def last_snapshot(folder):
    snaps = sorted(folder.glob("particles_*.csv"))
    with open(snaps[-1]) as f:
        rows = list(csv.DictReader(f))
    return int(snaps[-1].stem.split("_")[1]), rows


def test_stepping_from_python_gives_the_run_s_state(source, tmp_path, demcal_command):
    scene_file = source / "data/scenes/bonded_beam.toml"
    demcal_command("run", scene_file, "--out", tmp_path / "cli", "--quiet")
    steps, rows = last_snapshot(tmp_path / "cli")
    world = demcal.load_scene(scene_file).world()
    calls = []
    assert world.step(steps, progress=lambda done, n: calls.append((done, n)))
    assert world.step_count == steps
    assert calls[-1] == (steps, steps) and len(calls) == -(-steps // 500)
    x = world.positions
    v = world.velocities
    assert x.shape == (world.num_particles, 2)
    # The snapshot prints every number in its shortest round-trip form: equal means bitwise.
    for k, row in enumerate(rows):
        assert int(row["id"]) == k
        assert float(row["x[m]"]) == x[k, 0] and float(row["y[m]"]) == x[k, 1]
        assert float(row["vx[m/s]"]) == v[k, 0] and float(row["vy[m/s]"]) == v[k, 1]
        assert float(row["omega[rad/s]"]) == world.spins[k]
        assert float(row["r[m]"]) == world.radii[k]
    # Bonds and breaks: as breaks.csv.
    with open(tmp_path / "cli" / "breaks.csv") as f:
        breaks = list(csv.DictReader(f))
    b = world.breaks
    assert len(breaks) == len(b["step"]) > 0
    for k, row in enumerate(breaks):
        assert int(row["step"]) == b["step"][k] and int(row["bond"]) == b["bond"][k]
        assert row["mode"] == b["mode"][k]
        assert float(row["x[m]"]) == b["x"][k]
    bonds = world.bonds
    assert len(bonds["i"]) == world.bonds_created
    assert (~bonds["intact"]).sum() == len(breaks)
    # The World's snapshot is the run's file, byte for byte.
    world.write_snapshot(tmp_path / "py")
    name = f"particles_{steps:010d}.csv"
    assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()


def test_constant_arrays_are_read_only_views(source):
    world = demcal.load_scene(source / "data/scenes/two_discs.toml").world()
    r = world.radii
    assert not r.flags.writeable and not r.flags.owndata
    with pytest.raises(ValueError):
        r[0] = 1.0
    del world  # the view keeps the World alive
    assert r[0] == 0.01
    assert np.all(r > 0)


def test_a_bad_scene_names_file_and_key(source, tmp_path):
    bad = tmp_path / "bad.toml"
    text = (source / "data/scenes/two_discs.toml").read_text()
    bad.write_text(text.replace("steps = 2000", "steps = 2000\nstepz = 10", 1))
    with pytest.raises(demcal.ConfigError) as err:
        demcal.load_scene(bad)
    assert err.value.file.endswith("bad.toml")
    assert err.value.key == "simulation.stepz"


def test_velocities_set_between_steps_are_integrated(source):
    world = demcal.load_scene(source / "data/scenes/two_discs.toml").world()
    world.step(10)
    # Apart, away from each other: no contact, no gravity, so each disc moves at the velocity
    # set, x += v dt at every step.
    v = np.array([[-0.1, 0.02], [0.1, -0.03]])
    world.set_velocities(v)
    x = world.positions.copy()
    n = 200
    assert world.step(n)
    for _ in range(n):
        x = x + v * world.dt
    assert np.array_equal(world.positions, x)
    assert np.array_equal(world.velocities, v)
    with pytest.raises(ValueError, match="shape"):
        world.set_velocities(np.zeros((3, 2)))
    with pytest.raises(IndexError, match="no particle 7"):
        world.set_velocities(np.zeros((1, 2)), ids=[7])


def test_group_motion_changes_between_steps(source):
    world = demcal.load_scene(source / "data/scenes/bonded_beam.toml").world()
    clamp = world.group_names.index("clamp")
    ids = np.flatnonzero(world.groups == clamp)
    assert len(ids) > 0
    world.step(10)
    # A velocity set on a fixed component is ignored: the group prescribes it.
    world.set_velocities(np.full((len(ids), 2), 5.0), ids=list(ids))
    world.step(1)
    assert np.all(world.velocities[ids] == 0.0)
    # The group's prescribed velocity: its discs move with it.
    world.set_group_motion("clamp", velocity=(0.0, 0.01))
    x = world.positions[ids].copy()
    world.step(100)
    for _ in range(100):
        x = x + np.array([0.0, 0.01]) * world.dt
    assert np.array_equal(world.positions[ids], x)
    with pytest.raises(ValueError, match="no group 'clampp'"):
        world.set_group_motion("clampp", velocity=(0.0, 0.0))


def test_ctrl_c_stops_a_run_that_resumes_bitwise(source, tmp_path, demcal_command):
    import os
    import signal
    import threading
    scene_file = source / "data/bench/compress.toml"
    steps = 3000
    demcal_command("run", scene_file, "--out", tmp_path / "cli", "--steps", steps, "--threads", "1",
                   "--quiet")
    scene = demcal.load_scene(scene_file)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        scene.run(out=tmp_path / "py", steps=steps, threads=1)
    timer.cancel()
    stopped = json.loads((tmp_path / "py" / "summary.json").read_text())
    assert stopped["termination"] == "interrupted"
    assert 0 < stopped["steps"] < steps and stopped["steps"] % 100 == 0
    summary = scene.run(out=tmp_path / "py", steps=steps, threads=1, resume=True)
    assert summary["termination"] == "completed" and summary["start_step"] == stopped["steps"]
    for name in ["timeseries.csv", "checkpoint.bin", f"particles_{steps:010d}.csv"]:
        assert filecmp.cmp(tmp_path / "cli" / name, tmp_path / "py" / name, shallow=False), name


def test_a_scene_from_keywords_is_the_file_s(source, tmp_path):
    import tomllib
    path = source / "data/scenes/bonded_beam.toml"
    with open(path, "rb") as f:
        keys = tomllib.load(f)
    a = demcal.load_scene(path).run(out=tmp_path / "file")
    b = demcal.scene(folder=path.parent, **keys).run(out=tmp_path / "keywords")
    assert a["termination"] == b["termination"] == "completed"
    # resolved_scene.json names the scene's file ("<keyword arguments>" here); the rest is the same.
    import json
    ra, rb = (json.loads((tmp_path / d / "resolved_scene.json").read_text()) for d in ("file", "keywords"))
    assert ra["scene"] == rb["scene"]
    for d in ("file", "keywords"):
        (tmp_path / d / "resolved_scene.json").unlink()
    compare_folders(tmp_path / "file", tmp_path / "keywords")
    with pytest.raises(demcal.ConfigError) as e:
        demcal.scene(folder=path.parent, **dict(keys, dt_factor="fast"))
    assert "<keyword arguments>" in str(e.value)
