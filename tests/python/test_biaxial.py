"""demcal.biaxial against `demcal biaxial` on a small suite: the same files, the same numbers."""
import json

import numpy as np
import pytest

import demcal

# A small suite (about 0.5 s): fast profile, two pressures, a 2 km x 4 km specimen, 2 % strain.
OPTIONS = dict(profile="fast", pressures_mpa=[10, 40], width=2000.0, height=4000.0, max_strain=0.02)
CLI = ["--profile", "fast", "--pressures", "10,40", "--width", "2000", "--height", "4000",
       "--max-strain", "0.02", "--no-figures", "--quiet"]


def without_times(path):
    """summary.json without its wall-clock fields (times and the speeds made of them)."""
    def strip(o):
        if isinstance(o, dict):
            return {k: strip(v) for k, v in o.items()
                    if not k.endswith("time_s") and k != "particle_steps_per_second"}
        if isinstance(o, list):
            return [strip(v) for v in o]
        return o
    return strip(json.loads(path.read_text()))


def test_the_suite_is_the_command_s(source, tmp_path, demcal_command, monkeypatch):
    # The same relative path as the command's: it is written into material.toml and summary.json.
    monkeypatch.chdir(source)
    material = "data/materials/li2022.toml"
    demcal_command("biaxial", material, *CLI, "--out", tmp_path / "cli")
    calls = []
    r = demcal.biaxial(material, out=tmp_path / "py", progress=lambda t, done, total: calls.append((done, total)), **OPTIONS)
    # The files: byte for byte but for the tests' wall times.
    for name in ["peaks.csv", "residuals.csv", "material.toml"] + \
            [f"curves/{p.name}" for p in sorted((tmp_path / "cli" / "curves").iterdir())]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    cli_rows = [line.rsplit(",", 1)[0] for line in (tmp_path / "cli" / "tests.csv").read_text().splitlines()]
    py_rows = [line.rsplit(",", 1)[0] for line in (tmp_path / "py" / "tests.csv").read_text().splitlines()]
    assert cli_rows == py_rows
    assert without_times(tmp_path / "py" / "summary.json") == without_times(tmp_path / "cli" / "summary.json")
    # The returned dict is summary.json.
    cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert r["envelope"]["cohesion"] == cli["envelope"]["cohesion"]
    assert r["envelope"]["friction_angle_deg"] == cli["envelope"]["friction_angle_deg"]
    assert r["status"] == cli["status"]
    # The table: one row per test, as tests.csv.
    t = r["table"]
    assert list(t["confining_pressure"]) == [10e6, 40e6]
    assert np.array_equal(t["peak_deviator"], [x["peak_deviator"] for x in cli["tests"]])
    assert sorted(calls) == [(1, 2), (2, 2)]


def test_a_material_object_runs_the_same_suite(source):
    m = demcal.read_material(source / "data/materials/li2022.toml")
    a = demcal.biaxial(m, jobs=1, **OPTIONS)
    b = demcal.biaxial(str(source / "data/materials/li2022.toml"), jobs=2, **OPTIONS)
    assert a["envelope"]["cohesion"] == b["envelope"]["cohesion"]
    assert np.array_equal(a["table"]["peak_deviator"], b["table"]["peak_deviator"])


def test_bad_options_are_named(source, monkeypatch):
    monkeypatch.chdir(source)
    with pytest.raises(TypeError, match="pressure_mpa"):
        demcal.biaxial("data/materials/li2022.toml", pressure_mpa=[10])
    with pytest.raises(ValueError, match="profile"):
        demcal.biaxial("data/materials/li2022.toml", profile="slow")
    with pytest.raises(ValueError, match="pressure"):
        demcal.biaxial("data/materials/li2022.toml", pressures_mpa=[-1.0])


def test_ctrl_c_cancels_the_suite_at_once_and_writes_nothing(source, tmp_path, monkeypatch):
    import os
    import signal
    import threading
    import time
    monkeypatch.chdir(source)
    # The paper's profile and five pressures: tens of seconds; Ctrl-C after 1 s.
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        demcal.biaxial("data/materials/li2022.toml", out=tmp_path / "cancelled", profile="paper")
    assert time.monotonic() - t0 < 5.0  # cancelled within a step of each test, not at their end
    timer.cancel()
    assert not (tmp_path / "cancelled" / "summary.json").exists()
    # The cancellation is over: the next suite runs and gives the command's numbers.
    a = demcal.biaxial("data/materials/li2022.toml", **OPTIONS)
    b = demcal.biaxial("data/materials/li2022.toml", jobs=1, **OPTIONS)
    assert a["envelope"] == b["envelope"] and a["status"] == "ok"
