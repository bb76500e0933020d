"""eli-vib: vibration design checks for a rigid platform on elastic supports.

Conventions, stated once for the whole package:

* SI units throughout: m, kg, s, N, rad. Frequencies named ``*_hz`` are in
  Hz; ``omega`` is angular frequency in rad/s.
* Body axes: origin at the centre of mass, z up; the six degrees of freedom
  are :data:`DOF_NAMES`, in that order everywhere.

The Python API (:mod:`eli_vib.api`) is re-exported here, loaded on first
use: ``eli_vib.load``, ``eli_vib.modal``, ``eli_vib.check`` and the rest of
:data:`API`.
"""

import importlib

__version__ = "0.1.0"

DOF_NAMES: tuple[str, ...] = ("X", "Y", "Z", "phi_x", "phi_y", "phi_z")
"""Names and order of the six rigid-body degrees of freedom."""

AXES: tuple[str, ...] = ("x", "y", "z")
"""Translation directions of the body axes (and of a point's motion)."""

STANDARD_GRAVITY = 9.80665
"""Standard acceleration of gravity [m/s^2]."""

API = (
    "load",
    "modal",
    "sweep",
    "check",
    "simulate",
    "spectrum",
    "seismic",
    "study",
    "tune",
    "random",
)
"""The Python API (:mod:`eli_vib.api`), re-exported here on first use."""


def __getattr__(name: str) -> object:
    """``eli_vib.modal`` and the rest of :data:`API`, imported when first used.

    ``import eli_vib`` (and so ``eli-vib --help``) stays fast: the solver is
    loaded by the first call that needs it.
    """
    if name in API:
        return getattr(importlib.import_module("eli_vib.api"), name)
    raise AttributeError(f"module 'eli_vib' has no attribute {name!r}")
