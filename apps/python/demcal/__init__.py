"""demcal from Python: the C++ library of the `demcal` command, with numpy arrays.

Every function and its units: docs/python.md. Import from a build tree with
``PYTHONPATH=<build>/python``.
"""
from ._core import (  # noqa: F401
    __version__,
    ConfigError,
    Material,
    read_material,
    parse_material,
    material,
    Scene,
    load_scene,
    parse_scene,
    World,
)
from ._core import Objective as _Objective

import numpy as _np

from ._core import _biaxial

# The per-test columns of biaxial(...)["table"], as in tests.csv (SI units).
_TEST_COLUMNS = ("seed", "confining_pressure", "termination", "peak_deviator",
                 "axial_strain_at_peak", "residual_deviator", "youngs_modulus", "poisson_ratio",
                 "worst_servo_deviation")


def biaxial(material, out=None, progress=None, **options):
    """The biaxial suite of ``demcal biaxial``: same options (``-`` as ``_``), same numbers.

    material: a Material or the path of a material file. out: a folder to write the command's
    files into (summary.json, tests.csv, peaks.csv, residuals.csv, curves/, material.toml;
    no figures), or None. progress(test, done, total): called as each test finishes.
    Returns summary.json as a dict (calibration/suite_report.h: envelope, residual_envelope,
    seed_spread, by_seed, tests, options, timing; SI units, undefined numbers None) and
    "table": the tests as a dict of numpy arrays (pandas.DataFrame(result["table"])).
    """
    result = _biaxial(material, out=out, progress=progress, **options)
    tests = result["tests"]
    table = {}
    for key in _TEST_COLUMNS:
        values = [t[key] for t in tests]
        if key == "termination":
            table[key] = _np.array(values, dtype=object)
        elif key == "seed":
            table[key] = _np.array(values, dtype=_np.int64)
        else:
            table[key] = _np.array([_np.nan if v is None else v for v in values], dtype=float)
    result["table"] = table
    return result


from ._core import _analyze, _shortening  # noqa: E402


def analyze(snapshot_dir, out=None, **options):
    """The analysis of ``demcal analyze SNAPSHOT_DIR``: same options (``-`` as ``_``; ``fields``
    is the opposite of ``--no-fields``), same code, and with ``out`` the same files (no figures).

    snapshot_dir: the paper's ``x y r colour`` km snapshots or a demcal run's ``snapshots/``
    (its run.json one folder up gives the shortening per step, and adds the stress fields and
    bond breaks). out: the output folder, or None for a temporary one, removed afterwards.
    Returns a dict; lengths in m, stresses in Pa, angles in deg (docs/python.md):
    "wedges" (a dict of arrays, one row per snapshot), "surfaces" (per snapshot an (n, 2)
    array), "strain" (per snapshot the (ny, nx) cumulative and incremental fields, the faults
    and their activity; None for fewer than two snapshots or fields=False), "stress" (per
    stress file the grid cells, the bond breaks per shortening bin; None unless a run folder).
    """
    import tempfile
    import warnings
    if out is None:
        with tempfile.TemporaryDirectory(prefix="demcal_analyze_") as tmp:
            result = _analyze(snapshot_dir, tmp, **options)
        result["out"] = None
    else:
        result = _analyze(snapshot_dir, out, **options)
    stress = result.get("stress")
    if stress is not None and stress["errors"]:
        warnings.warn("demcal.analyze: " + "; ".join(stress["errors"]), RuntimeWarning, stacklevel=2)
    return result


def shortening(config, out=None, from_=None, total_shortening=None, material=None, resume=False,
               overwrite=False, threads=-1, analysis=True, progress=None):
    """The sandbox run of ``demcal shortening CONFIG.toml`` (same outputs in ``out``, default the
    config's output.dir), then, when it completed and ``analysis`` is true, the analysis of its
    snapshots into OUT/analysis as the command does (no figures).

    from_: an initial model file (``--from``); total_shortening [m]; material: a Material or a
    material file (``--material``); threads -1: the config's. progress(step, end_step): every
    1,000 steps. Ctrl-C stops the run within 100 steps of the shortening, with checkpoint.bin
    and summary.json (termination "interrupted") written there, and raises KeyboardInterrupt;
    ``resume=True`` continues it bitwise.
    Returns summary.json as a dict, with "analysis": demcal.analyze's result (or None).
    """
    import os
    summary = _shortening(config, out=out, from_=from_, total_shortening=total_shortening,
                          material=material, resume=resume, overwrite=overwrite,
                          threads=threads, progress=progress)
    summary["analysis"] = None
    if analysis and summary["termination"] == "completed":
        run = summary["output_dir"]
        summary["analysis"] = analyze(os.path.join(run, "snapshots"), out=os.path.join(run, "analysis"))
    return summary


from ._core import _ucs, _brazilian, _repose  # noqa: E402


def _lab_table(result):
    """The seeds as a dict of numpy arrays: seed, status and every property [SI units]."""
    seeds = result["seeds"]
    names = sorted({k for s in seeds for k in s["properties"]})
    table = {"seed": _np.array([s["seed"] for s in seeds], dtype=_np.int64),
             "status": _np.array([s["status"] for s in seeds], dtype=object)}
    for k in names:
        values = [s["properties"].get(k, {}).get("value") for s in seeds]
        table[k] = _np.array([_np.nan if v is None else v for v in values], dtype=float)
    result["table"] = table
    return result


def ucs(material, out=None, progress=None, **options):
    """The unconfined compression test of ``demcal ucs``: same options (docs/python.md), same numbers.

    material: a Material or a material file. out: a folder for the command's files (summary.json,
    curves/, material.toml; no figures), or None. progress(seed, done, total) as each seed ends.
    Returns summary.json as a dict (docs/lab-tests.md; SI units, undefined numbers None); each
    seed's entry has "curve_data" and "table_data" (dicts of numpy arrays by column name with
    its unit), and "table" holds the seeds' properties as arrays (pandas.DataFrame(r["table"])).
    """
    return _lab_table(_ucs(material, out=out, progress=progress, **options))


def brazilian(material, out=None, progress=None, **options):
    """The Brazilian test of ``demcal brazilian``; ``ucs=PATH/summary.json`` adds
    ucs_to_tensile_ratio. Arguments and result as demcal.ucs."""
    return _lab_table(_brazilian(material, out=out, progress=progress, **options))


def repose(material, out=None, progress=None, **options):
    """The angle of repose test of ``demcal repose``. Arguments and result as demcal.ucs."""
    return _lab_table(_repose(material, out=out, progress=progress, **options))


from ._core import _calibrate, _to_toml  # noqa: E402


def campaign_file(campaign, folder):
    """Writes a campaign given as Python objects into ``folder`` and returns its path.

    campaign: a dict with the keys of a campaign file (docs/calibration.md): name, material,
    targets, parameter (a list of dicts), suite, method, quick, validation, bayesian, ... .
    ``material`` may be a Material (written to folder/material.toml) or a path; ``targets`` a
    dict with the keys of a target file (name, target: a list of dicts; written to
    folder/targets.toml) or a path. Relative paths are taken from the current directory.
    The campaign goes to folder/campaign.toml, which the result's config.json and report.md
    then name. A path given instead of a dict is returned as it is.
    """
    import os
    if not isinstance(campaign, dict):
        return campaign
    os.makedirs(folder, exist_ok=True)
    c = dict(campaign)
    material = c.get("material")
    if isinstance(material, Material):
        path = os.path.join(folder, "material.toml")
        material.write(path, "Start material of a campaign given from Python")
        c["material"] = os.path.abspath(path)
    elif material is not None:
        c["material"] = os.path.abspath(os.fspath(material))
    targets = c.get("targets")
    if isinstance(targets, dict):
        path = os.path.join(folder, "targets.toml")
        with open(path, "w") as f:
            f.write("# Targets of a campaign given from Python\n" + _to_toml(targets))
        c["targets"] = os.path.abspath(path)
    elif targets is not None:
        c["targets"] = os.path.abspath(os.fspath(targets))
    path = os.path.join(folder, "campaign.toml")
    with open(path, "w") as f:
        f.write("# A campaign given from Python (demcal.campaign_file)\n" + _to_toml(c))
    return path


class Objective(_Objective):
    """A campaign's objective as a callable (docs/python.md). ``campaign``: a campaign file, or
    a dict as demcal.campaign_file takes (written into ``folder``, default a temporary one)."""

    def __init__(self, campaign, quick=False, log=None, resume=True, folder=None):
        if isinstance(campaign, dict):
            import tempfile
            folder = folder or tempfile.mkdtemp(prefix="demcal_campaign_")
            campaign = campaign_file(campaign, folder)
        super().__init__(campaign, quick=quick, log=log, resume=resume)


def calibrate(campaign, out=None, method=None, quick=False, resume=False, progress=None):
    """The calibration campaign of ``demcal calibrate CONFIG.toml``: the same search, the same
    files in ``out`` (default out/calibrate_<name>[_quick]; no figures).

    campaign: a campaign file, or a dict as demcal.campaign_file takes (written into
    OUT/inputs). method: replaces the file's (``--method``); quick: its [quick] preset.
    progress(line): the command's progress lines. A folder that holds an evaluations.csv is
    refused unless resume=True, which takes the known points from it. Ctrl-C cancels the
    evaluations in progress at once (they are not logged) and stops the campaign, with every
    finished evaluation in evaluations.csv and no other file written, and raises
    KeyboardInterrupt; resume=True continues it.
    Returns summary.json as a dict (calibration/campaign_report.h; SI units), with "out".
    """
    import os
    if isinstance(campaign, dict):
        if out is None:
            raise ValueError("calibrate: a campaign given as a dict needs an out folder")
        log = os.path.join(os.fspath(out), "evaluations.csv")
        if not resume and os.path.exists(log):  # refused before its inputs are overwritten
            raise ValueError(f"calibrate: {log} exists: give resume=True to continue that campaign, or another out")
        campaign = campaign_file(campaign, os.path.join(os.fspath(out), "inputs"))
    return _calibrate(campaign, out=out, method=method or "", quick=quick, resume=resume, progress=progress)


def scene(folder=None, **keys):
    """A scene from keyword arguments with the keys of a scene file (docs/scene-format.md):
    ``scene(name=..., particles=[...], output={...}, ...)``; dicts are tables, lists arrays.
    Relative paths in it are taken from ``folder`` (default the current directory). Errors name
    the key as in a file called ``<keyword arguments>``."""
    import os
    base = os.path.abspath(os.fspath(folder) if folder is not None else os.getcwd())
    return parse_scene(_to_toml(keys), os.path.join(base, "<keyword arguments>"))
