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
    Objective,
)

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
