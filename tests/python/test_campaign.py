"""demcal.calibrate against `demcal calibrate` on a tiny campaign given as Python objects: the
same search and files; Ctrl-C between evaluations, then a resume, gives the same result."""
import csv
import json
import os
import signal

import pytest

import demcal

# Three evaluations of a small suite (fast profile, 2 km x 4 km, 10 and 40 MPa, seed 1; about
# a second each), no validation.
def tiny_campaign(source, material):
    return {
        "name": "python_tiny",
        "material": material,
        "targets": {"name": "tiny", "target": [
            {"observable": "cohesion", "value": 10.5e6, "tolerance": 0.1e6},
            {"observable": "friction_angle_deg", "value": 18.6, "tolerance": 0.1}]},
        "parameter": [
            {"name": "bonds.shear_strength", "lower": 5.0e6, "upper": 8.0e7, "scaling": "log"},
            {"name": "contact.friction", "lower": 0.1, "upper": 1.0, "scaling": "linear"}],
        "suite": {"profile": "fast", "width": 2000.0, "height": 4000.0, "pressures": [10e6, 40e6],
                  "max_strain": 0.02, "seeds": [1]},
        "method": {"name": "bobyqa", "max_evaluations": 3},
        "validation": {"seeds": []},
    }


def evaluations(path):
    """The log's rows without the wall-time column."""
    lines = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    rows = list(csv.reader(lines))
    keep = [k for k, name in enumerate(rows[0]) if "time" not in name]
    return [[r[k] for k in keep] for r in rows]


def history(folder):
    """history.csv without its elapsed-time column."""
    rows = list(csv.reader(line for line in (folder / "history.csv").read_text().splitlines()
                           if line and not line.startswith("#")))
    keep = [k for k, name in enumerate(rows[0]) if "elapsed" not in name and "time" not in name]
    return [[r[k] for k in keep] for r in rows]


def comparable(summary):
    def strip(o):
        if isinstance(o, dict):
            return {k: strip(v) for k, v in o.items()
                    if not k.endswith("time_s") and k not in ("elapsed_s", "command_line", "out", "from_log",
                                                              "simulations_run")}
        if isinstance(o, list):
            return [strip(v) for v in o]
        return o
    return strip(summary)


@pytest.fixture(scope="module")
def campaign(source, tmp_path_factory):
    root = tmp_path_factory.mktemp("campaign")
    material = demcal.read_material(source / "data/materials/li2022.toml")
    path = demcal.campaign_file(tiny_campaign(source, material), root / "inputs")
    return root, path


def test_the_campaign_is_the_command_s(campaign, demcal_command):
    root, path = campaign
    done = demcal_command("calibrate", path, "--out", root / "cli", "--no-figures", "--quiet", check=False)
    assert done.returncode in (0, 3), done.stderr  # hit, or not reached (three evaluations are few)
    lines = []
    r = demcal.calibrate(path, out=root / "py", progress=lines.append)
    assert r["status"] in ("hit", "not_reached") and r["out"] == str(root / "py")
    assert len([line for line in lines if line.startswith("[")]) == 3
    assert evaluations(root / "py" / "evaluations.csv") == evaluations(root / "cli" / "evaluations.csv")
    assert len(evaluations(root / "py" / "evaluations.csv")) == 1 + 3
    for name in ("calibrated_material.toml", "config.json"):
        assert (root / "py" / name).read_bytes() == (root / "cli" / name).read_bytes(), name
    assert comparable(json.loads((root / "py" / "summary.json").read_text())) == \
        comparable(json.loads((root / "cli" / "summary.json").read_text()))
    assert comparable(r) == comparable(json.loads((root / "py" / "summary.json").read_text()))
    assert history(root / "py") == history(root / "cli")
    # The log is never overwritten.
    with pytest.raises(ValueError, match="resume=True"):
        demcal.calibrate(path, out=root / "py")


def test_ctrl_c_between_evaluations_then_resume(campaign):
    root, path = campaign
    out = root / "interrupted"

    def interrupt_after_first(line):
        if line.startswith("[1/"):
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        demcal.calibrate(path, out=out, progress=interrupt_after_first)
    assert len(evaluations(out / "evaluations.csv")) == 1 + 1  # the header and the finished one
    assert not (out / "summary.json").exists()
    r = demcal.calibrate(path, out=out, resume=True)
    assert r["status"] in ("hit", "not_reached")
    assert evaluations(out / "evaluations.csv") == evaluations(root / "cli" / "evaluations.csv")
    assert (out / "calibrated_material.toml").read_bytes() == (root / "cli" / "calibrated_material.toml").read_bytes()
    assert comparable(r) == comparable(json.loads((root / "cli" / "summary.json").read_text()))


def test_a_campaign_dict_runs_and_an_objective_takes_one(source, tmp_path):
    material = source / "data/materials/li2022.toml"
    campaign = tiny_campaign(source, os.path.relpath(material))  # a relative path, from the cwd
    campaign["method"]["max_evaluations"] = 1
    r = demcal.calibrate(campaign, out=tmp_path / "dict")
    assert (tmp_path / "dict" / "inputs" / "campaign.toml").exists()
    assert r["simulations"] == 1
    f = demcal.Objective(campaign)
    assert [p["name"] for p in f.parameters] == ["bonds.shear_strength", "contact.friction"]
    bad = dict(campaign, method={"name": "simplex"})
    with pytest.raises(demcal.ConfigError) as e:
        demcal.calibrate(bad, out=tmp_path / "bad")
    assert e.value.key == "method.name" and "simplex" in str(e.value)
    # An existing campaign's folder is refused before its inputs are touched.
    before = (tmp_path / "dict" / "inputs" / "campaign.toml").read_bytes()
    with pytest.raises(ValueError, match="resume=True"):
        demcal.calibrate(dict(campaign, name="another"), out=tmp_path / "dict")
    assert (tmp_path / "dict" / "inputs" / "campaign.toml").read_bytes() == before


def test_ctrl_c_during_the_validation_writes_no_result(source, tmp_path):
    material = demcal.read_material(source / "data/materials/li2022.toml")
    campaign = tiny_campaign(source, material)
    campaign["method"]["max_evaluations"] = 1
    campaign["validation"] = {"seeds": [2, 3]}
    out = tmp_path / "validation"

    def interrupt_at_validation(line):
        if line.startswith("validation of"):
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        demcal.calibrate(campaign, out=out, progress=interrupt_at_validation)
    assert len(evaluations(out / "evaluations.csv")) == 1 + 1
    for name in ("summary.json", "report.md", "history.csv", "calibrated_material.toml"):
        assert not (out / name).exists(), name
    r = demcal.calibrate(campaign, out=out, resume=True)
    assert r["simulations_run"] == 0 and r["validation"]["status"] != "tests_failed"
    assert len(r["validation"]["seeds"]) == 2
