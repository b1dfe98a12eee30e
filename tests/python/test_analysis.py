"""demcal.shortening and demcal.analyze against `demcal shortening` and `demcal analyze`: the
same files, and arrays that hold what the files hold (lengths in m, stresses in Pa)."""
import csv
import json
import os
import pathlib
import signal

import numpy as np
import pytest

import demcal

REDUCED = "data/shortening/reduced.toml"  # 507 rock discs, 2 km of shortening, about 1 s
# Files whose content names the output folder or a wall time; compared without those keys.
WITH_PATHS_OR_TIMES = {"summary.json", "run_fields.json", "strain_summary.json"}
UNSTABLE_KEYS = ("output_dir", "run_dir", "snapshot_folder", "seconds", "settling_particle_steps_per_second",
                 "particle_steps_per_second")


def comparable_json(path):
    def strip(o):
        if isinstance(o, dict):
            return {k: strip(v) for k, v in o.items() if k not in UNSTABLE_KEYS and not k.endswith("time_s")}
        if isinstance(o, list):
            return [strip(v) for v in o]
        return o
    return strip(json.loads(path.read_text()))


def compare_run_folders(a, b, skip=()):
    files = sorted(p.relative_to(a).as_posix() for p in a.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(b).as_posix() for p in b.rglob("*") if p.is_file())
    for name in files:
        if name in skip:
            continue
        if pathlib.PurePosixPath(name).name in WITH_PATHS_OR_TIMES:
            assert comparable_json(a / name) == comparable_json(b / name), name
        else:
            assert (a / name).read_bytes() == (b / name).read_bytes(), name
    return files


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def g(v, digits=10):
    """A number as the C++ tables print it (printf %.<digits>g)."""
    return "nan" if np.isnan(v) else f"{v:.{digits}g}"


@pytest.fixture(scope="module")
def reduced(source, tmp_path_factory):
    """The reduced sandbox run by the command and from Python, once for this file's tests."""
    import subprocess
    root = tmp_path_factory.mktemp("reduced")
    binary = os.environ.get("DEMCAL_BINARY", str(source / "build" / "apps" / "demcal"))
    subprocess.run([binary, "shortening", REDUCED, "--out", root / "cli", "--quiet", "--no-figures"],
                   cwd=source, check=True, capture_output=True)
    steps = []
    old = os.getcwd()
    os.chdir(source)
    try:
        summary = demcal.shortening(REDUCED, out=root / "py", progress=lambda s, end: steps.append((s, end)))
    finally:
        os.chdir(old)
    return root, summary, steps


def test_the_run_and_its_analysis_are_the_command_s(reduced):
    root, summary, steps = reduced
    assert summary["termination"] == "completed"
    assert summary["shortening_m"] == pytest.approx(2000.0)
    assert steps[-1] == (20000, 20000) and steps[0] == (1000, 20000)
    files = compare_run_folders(root / "cli", root / "py")
    assert "analysis/wedge.csv" in files and "analysis/stress/stress_0000020000.csv" in files


def test_wedge_arrays_hold_wedge_csv(reduced):
    root, summary, _ = reduced
    w = summary["analysis"]["wedges"]
    table = rows(root / "cli" / "analysis" / "wedge.csv")
    assert list(w["snapshot"]) == [r["snapshot"] for r in table]
    for key in ("shortening", "height", "width", "crest_x", "crest_y", "toe_x", "toe_y", "wall_x"):
        assert [g(v * 1e-3) for v in w[key]] == [r[f"{key}[km]"] for r in table], key
    assert [g(v) for v in w["slope_angle_deg"]] == [r["slope_angle[deg]"] for r in table]
    assert list(w["particles"]) == [int(r["particles[-]"]) for r in table]
    assert w["found"].all()
    surfaces = summary["analysis"]["surfaces"]
    assert len(surfaces) == len(table) and surfaces[-1].shape[1] == 2
    assert [s.shape[0] for s in surfaces] == [int(r["surface_points[-]"]) for r in table]


def test_strain_grids_and_faults_hold_the_files(reduced):
    root, summary, _ = reduced
    strain = summary["analysis"]["strain"]
    assert strain["ok"]
    snaps = strain["snapshots"]
    assert [s["snapshot"] for s in snaps] == list(summary["analysis"]["wedges"]["snapshot"])
    assert snaps[0]["incremental"] is None and snaps[1]["incremental"] is not None
    checked = 0
    for s in snaps:
        table = rows(root / "cli" / "analysis" / "strain" / f"strain_{pathlib.Path(s['snapshot']).stem}.csv")
        occupied = s["occupied"]
        assert occupied.shape == (s["ny"], s["nx"]) and occupied.sum() == len(table)
        for r in table:
            i, j = int(r["i[-]"]), int(r["j[-]"])
            assert occupied[j, i]
            assert g(s["origin"][0] + (i + 0.5) * s["cell_size"]) == r["x[m]"]
            c = s["cumulative"]
            assert g(c["distortional"][j, i], 6) == r["distortional_cum[-]"]
            assert g(c["volumetric"][j, i], 6) == r["volumetric_cum[-]"]
            assert c["particles"][j, i] == int(r["particles_cum[-]"])
            if s["incremental"] is not None:
                assert g(s["incremental"]["distortional"][j, i], 6) == r["distortional_inc[-]"]
            checked += 1
    assert checked > 500
    faults = strain["faults"]
    table = rows(root / "cli" / "analysis" / "faults.csv")
    assert list(faults["label"]) == [r["label"] for r in table]
    assert list(faults["id"]) == [int(r["id"]) for r in table]
    assert [g(v * 1e-3) for v in faults["onset_shortening"]] == [r["onset_shortening[km]"] for r in table]
    assert list(faults["sense"]) == [r["sense"] for r in table]
    activity = rows(root / "cli" / "analysis" / "fault_activity.csv")
    assert len(strain["activity"]["fault"]) == len(activity)
    assert [faults["id"][f] for f in strain["activity"]["fault"]] == [int(r["fault_id"]) for r in activity]


def test_stress_fields_and_breaks_hold_the_files(reduced):
    root, summary, _ = reduced
    stress = summary["analysis"]["stress"]
    assert stress["status"] == "ok"
    assert [f["file"] for f in stress["fields"]] == sorted(p.name for p in (root / "cli" / "snapshots").glob("stress_*.csv"))
    for f in stress["fields"]:
        table = rows(root / "cli" / "analysis" / "stress" / f["file"])
        assert list(f["ix"]) == [int(r["ix"]) for r in table]
        for key, column in (("sxx", "sxx[Pa]"), ("syy", "syy[Pa]"), ("sxy", "sxy[Pa]"), ("sigma1", "sigma1[Pa]"),
                            ("sigma3", "sigma3[Pa]"), ("angle1_deg", "sigma1_angle[deg]"), ("x", "x[m]")):
            assert [g(v) for v in f[key]] == [r[column] for r in table], (f["file"], key)
    breaks = rows(root / "cli" / "analysis" / "bond_breaks.csv")
    assert list(stress["breaks"]["cumulative"]) == [int(r["cumulative"]) for r in breaks]
    assert stress["totals"]["breaks"] == summary["bonds_broken_tension"] + summary["bonds_broken_shear"]
    assert sorted(stress["monitoring"]) == ["PF1", "PF2", "PF3", "PF4"]


def test_ctrl_c_stops_the_shortening_and_a_resume_finishes_it_bitwise(source, reduced, tmp_path, monkeypatch):
    root, _, _ = reduced
    monkeypatch.chdir(source)
    out = tmp_path / "run"

    def interrupt_at_5000(step, end):
        if step == 5000:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        demcal.shortening(REDUCED, out=out, progress=interrupt_at_5000)
    s = json.loads((out / "summary.json").read_text())
    assert s["termination"] == "interrupted" and s["steps"] == 5000
    assert not (out / "analysis").exists()
    resumed = demcal.shortening(REDUCED, out=out, resume=True)
    assert resumed["termination"] == "completed" and resumed["start_step"] == 5000
    # Everything as the uninterrupted command's run; checkpoint.bin, timeseries.csv, breaks.csv
    # and every snapshot byte for byte.
    compare_run_folders(root / "cli", out, skip={"summary.json"})
    a, b = comparable_json(root / "cli" / "summary.json"), comparable_json(out / "summary.json")
    assert b.pop("start_step") == 5000 and b.pop("snapshots_written") == 3  # since the resume
    a.pop("start_step"), a.pop("snapshots_written")
    assert a == b


def test_an_exception_in_progress_stops_the_run_resumably(source, tmp_path, monkeypatch):
    monkeypatch.chdir(source)

    def fail(step, end):
        if step == 3000:
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        demcal.shortening(REDUCED, out=tmp_path / "run", progress=fail)
    s = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert s["termination"] == "interrupted" and s["steps"] == 3000


def test_the_paper_s_snapshots_are_analysed_as_by_the_command(source, tmp_path, demcal_command, li2022_data):
    snapshots = li2022_data / "snapshots"
    demcal_command("analyze", snapshots, "--out", tmp_path / "cli", "--no-figures", "--quiet")
    r = demcal.analyze(snapshots, out=tmp_path / "py")
    compare_run_folders(tmp_path / "cli", tmp_path / "py")
    assert r["stress"] is None and r["format"] == "paper_km"
    assert len(r["wedges"]["height"]) == 21 and r["wedges"]["found"].all()
    # Without a folder: the same numbers, nothing left behind.
    t = demcal.analyze(snapshots, fields=False)
    assert t["out"] is None and t["strain"] is None
    np.testing.assert_array_equal(t["wedges"]["height"], r["wedges"]["height"])


def test_bad_analysis_options_are_named(source, tmp_path):
    with pytest.raises(TypeError, match="strain_size"):
        demcal.analyze(source / "data", strain_size=100.0)
    with pytest.raises(ValueError, match="slope_trim"):
        demcal.analyze(source / "data", slope_trim="both")
    with pytest.raises(ValueError, match="fit_radius"):
        demcal.analyze(source / "data", fit_radius=-1.0)
    with pytest.raises(ValueError, match="no_such_folder"):
        demcal.analyze(tmp_path / "no_such_folder")
    with pytest.raises(demcal.ConfigError) as e:
        demcal.shortening(source / "data/shortening/reduced.toml", out=tmp_path / "x", material=tmp_path / "none.toml")
    assert "none.toml" in str(e.value)
