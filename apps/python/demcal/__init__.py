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
