"""demcal.ucs, demcal.brazilian and demcal.repose against their commands on small specimens:
the same files, the same numbers, the curves as arrays."""
import csv
import json

import numpy as np
import pytest

import demcal

ROCK = "data/materials/li2022.toml"
SAND = "data/materials/li2021_sand.toml"
TIME_KEYS = ("seconds", "particle_steps_per_second", "wall_time_s")


def without_times(o):
    if isinstance(o, dict):
        return {k: without_times(v) for k, v in o.items() if k not in TIME_KEYS and not k.endswith("_seconds")}
    if isinstance(o, list):
        return [without_times(v) for v in o]
    return o


def compare_lab_folders(a, b):
    files = sorted(p.relative_to(a).as_posix() for p in a.rglob("*") if p.is_file() and p.suffix != ".png")
    assert files == sorted(p.relative_to(b).as_posix() for p in b.rglob("*") if p.is_file())
    for name in files:
        if name == "summary.json":
            assert without_times(json.loads((a / name).read_text())) == without_times(json.loads((b / name).read_text()))
        else:
            assert (a / name).read_bytes() == (b / name).read_bytes(), name
    return files


def curve_columns(path):
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    rows = list(csv.reader(lines))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


@pytest.mark.parametrize("test, material, cli, options", [
    ("ucs", ROCK, ["--width", "2000", "--height", "4000"], dict(width=2000.0, height=4000.0)),
    ("brazilian", ROCK, ["--diameter", "2000", "--seeds", "2"], dict(diameter=2000.0, seeds=2)),
    ("repose", SAND, ["--width", "0.012", "--height", "0.005", "--friction", "0.3"],
     dict(width=0.012, height=0.005, friction=0.3)),
])
def test_the_test_is_the_command_s(test, material, cli, options, source, tmp_path, demcal_command, monkeypatch):
    monkeypatch.chdir(source)  # the same relative material path as the command's (it is written down)
    demcal_command(test, material, *cli, "--no-figures", "--quiet", "--out", tmp_path / "cli")
    seen = []
    r = getattr(demcal, test)(material, out=tmp_path / "py", progress=lambda s, done, total: seen.append((done, total)),
                              **options)
    files = compare_lab_folders(tmp_path / "cli", tmp_path / "py")
    assert "material.toml" in files and any(f.startswith("curves/") for f in files)
    assert r["status"] == "ok" and r["test"] == test
    assert seen[-1] == (len(r["seeds"]), len(r["seeds"]))
    # The arrays are the files' numbers (written in their shortest exact form).
    for seed in r["seeds"]:
        header, values = curve_columns(tmp_path / "cli" / seed["curve"])
        assert list(seed["curve_data"]) == header
        for k, name in enumerate(header):
            np.testing.assert_array_equal(seed["curve_data"][name], values[:, k])
        for name, path in seed["tables"].items():
            header, values = curve_columns(tmp_path / "cli" / path)
            assert list(seed["table_data"][name]) == header
            for k, column in enumerate(header):
                np.testing.assert_array_equal(seed["table_data"][name][column],
                                              values[:, k] if len(values) else np.empty(0))
    # The table: one row per seed, the properties in SI units.
    prop = {"ucs": "ucs", "brazilian": "tensile_strength", "repose": "repose_angle_deg"}[test]
    assert list(r["table"]["seed"]) == [s["seed"] for s in r["seeds"]]
    assert list(r["table"][prop]) == [s["properties"][prop]["value"] for s in r["seeds"]]
    # Without a folder: the same numbers, from a Material object too.
    again = getattr(demcal, test)(demcal.read_material(material), **options)
    np.testing.assert_array_equal(again["table"][prop], r["table"][prop])


def test_the_ucs_to_tensile_ratio(source, tmp_path, monkeypatch):
    monkeypatch.chdir(source)
    u = demcal.ucs(ROCK, out=tmp_path / "ucs", width=2000.0, height=4000.0)
    b = demcal.brazilian(ROCK, diameter=2000.0, ucs=tmp_path / "ucs" / "summary.json")
    ratio = b["summary"]["ucs_to_tensile_ratio"]["mean"]
    assert ratio == pytest.approx(u["summary"]["ucs"]["mean"] / b["summary"]["tensile_strength"]["mean"], rel=1e-12)
    # A summary of another material is refused before anything runs.
    with pytest.raises(ValueError, match="differs from"):
        demcal.brazilian(SAND, diameter=2000.0, ucs=tmp_path / "ucs" / "summary.json")


def test_bad_lab_options_are_named(source, monkeypatch):
    monkeypatch.chdir(source)
    with pytest.raises(TypeError, match="diameter"):
        demcal.ucs(ROCK, diameter=2000.0)
    with pytest.raises(TypeError, match="wall_friction"):
        demcal.repose(SAND, wall_friction=0.1)
    with pytest.raises(ValueError, match="seeds"):
        demcal.ucs(ROCK, seeds=0)
    with pytest.raises(ValueError, match="min_particles"):
        demcal.repose(SAND, width=0.004, height=0.002)
    with pytest.raises(demcal.ConfigError):
        demcal.ucs("data/materials/no_such.toml")
    # The command line's range checks (lab_command.cpp).
    with pytest.raises(ValueError, match="dt"):
        demcal.ucs(ROCK, dt=0.0)
    with pytest.raises(ValueError, match="post_peak_stop"):
        demcal.brazilian(ROCK, post_peak_stop=0.995)
    with pytest.raises(ValueError, match="dt_safety"):
        demcal.repose(SAND, dt_safety=1e-4)
    with pytest.raises(ValueError, match="max_strain"):
        demcal.biaxial(ROCK, max_strain=1.5)


def test_ctrl_c_cancels_a_call_in_another_thread_too(source, monkeypatch):
    """The request is process-wide: a lab test in a second Python thread raises as well (the
    scene runner's and the shortening's side of it, a checkpointed stop, is tested in C++)."""
    import os
    import signal
    import threading
    monkeypatch.chdir(source)
    outcome = {}

    def other():
        try:
            demcal.ucs(ROCK, seeds=2, jobs=1)
            outcome["ucs"] = "finished"
        except KeyboardInterrupt:
            outcome["ucs"] = "KeyboardInterrupt"

    thread = threading.Thread(target=other)
    thread.start()
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        demcal.ucs(ROCK, seeds=2, jobs=1)
    thread.join()
    timer.cancel()
    assert outcome["ucs"] == "KeyboardInterrupt"
    # Both calls over, the request is cleared: the next call runs in full.
    assert demcal.ucs(ROCK, width=2000.0, height=4000.0)["status"] == "ok"


def test_ctrl_c_cancels_the_tests_and_writes_no_summary(source, tmp_path, monkeypatch):
    import os
    import signal
    import threading
    import time
    monkeypatch.chdir(source)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        demcal.ucs(ROCK, out=tmp_path / "ucs", seeds=4, jobs=2)  # 4 km x 8 km specimens: about 4 s each
    assert time.monotonic() - t0 < 2.5  # cancelled within a step, not at the tests' end
    timer.cancel()
    assert not (tmp_path / "ucs" / "summary.json").exists()
    assert (tmp_path / "ucs" / "material.toml").exists()  # written before the tests, as the command does
