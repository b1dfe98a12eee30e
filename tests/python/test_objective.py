"""demcal.Objective: a campaign's objective as a Python callable, against demcal's own suite."""
import tomllib

import numpy as np
import pytest

import demcal

CAMPAIGN = "data/calibrations/li2022.toml"
POINT = [3.0e7, 0.45]  # bonds.shear_strength [Pa], contact.friction [-]


@pytest.fixture(scope="module")
def evaluated(tmp_path_factory, source):
    log = tmp_path_factory.mktemp("objective") / "evaluations.csv"
    f = demcal.Objective(source / CAMPAIGN, quick=True, log=log, resume=False)
    return f, f(POINT), log, source


def test_the_observables_are_the_suite_s(evaluated):
    f, e, _, _ = evaluated
    assert e["status"] == "ok" and not e["from_log"]
    # The campaign's quick suite: the fast profile on the paper's specimen size, seed 1.
    r = demcal.biaxial(f.material(POINT), profile="fast", width=4000.0, height=8000.0)
    assert e["observables"]["cohesion"] == r["envelope"]["cohesion"]
    assert e["observables"]["friction_angle_deg"] == r["envelope"]["friction_angle_deg"]


def test_residuals_are_weighted_misfits(evaluated):
    f, e, _, _ = evaluated
    expected = [t["weight"] * (e["observables"][t["observable"]] - t["value"]) / t["tolerance"]
                for t in f.targets]
    assert np.array_equal(e["residuals"], expected)
    assert e["objective"] == pytest.approx(float(np.sum(np.square(expected))), rel=1e-14)


def test_the_log_holds_the_evaluation_and_serves_it_again(evaluated):
    f, e, log, source = evaluated
    runs = f.simulations_run
    again = f(POINT)
    assert again["from_log"] and f.simulations_run == runs
    assert np.array_equal(again["residuals"], e["residuals"])
    rows = [line for line in log.read_text().splitlines() if line and not line.startswith("#")]
    assert rows[0].startswith("index[-],status,bonds.shear_strength[Pa],contact.friction[-]")
    assert len(rows) == 2  # the header and one evaluation
    resumed = demcal.Objective(source / CAMPAIGN, quick=True, log=log)
    r = resumed(POINT)
    assert r["from_log"] and resumed.simulations_run == 0
    assert r["observables"] == e["observables"]


def test_parameters_bounds_and_material(evaluated):
    f, _, _, _ = evaluated
    assert [p["name"] for p in f.parameters] == ["bonds.shear_strength", "contact.friction"]
    lower, upper = f.bounds
    assert list(lower) == [5.0e6, 0.1] and list(upper) == [8.0e7, 1.0]
    assert list(f.start) == [p["start"] for p in f.parameters]
    m = tomllib.loads(f.material(POINT).to_toml())
    assert m["bonds"]["shear_strength"] == POINT[0] and m["contact"]["friction"] == POINT[1]
    with pytest.raises(ValueError, match="2 parameters"):
        f([1.0])


def test_ctrl_c_during_an_evaluation_logs_nothing(source, tmp_path):
    import os
    import signal
    import threading
    log = tmp_path / "evaluations.csv"
    f = demcal.Objective(source / CAMPAIGN, quick=True, log=log, resume=False)
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        f(POINT)
    timer.cancel()
    rows = [line for line in log.read_text().splitlines() if line and not line.startswith("#")]
    assert len(rows) == 1  # the header only: a cancelled evaluation is not a result
    e = f(POINT)  # runs again, in full
    assert e["status"] == "ok" and not e["from_log"]
    g = demcal.Objective(source / CAMPAIGN, quick=True)
    assert g(POINT)["observables"] == e["observables"]
