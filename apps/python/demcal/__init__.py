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
