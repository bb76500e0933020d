"""The Python API: what each command does, callable without the command line.

Each function takes a platform file (a path, ``"-"`` for standard input,
``None`` for ``./eli-vib.yaml`` else the built-in example, as the CLI does)
or a :class:`~eli_vib.design.Design`, keyword options that mirror the
command's flags, and a ``note`` callable that receives each warning line
(default: :func:`warnings.warn` with :class:`~eli_vib.errors.EliVibWarning`).
It returns the result object that the report writers take. Errors are the
exceptions of :mod:`eli_vib.errors` (``InputError``, ``UsageError``); a
design that fails its checks is not an error here: :func:`check` returns a
result whose ``passed`` is False.

The functions are imported on first use (one private module per command,
``_modal`` ... ``_tune``, ``_report``), so that
``import eli_vib`` stays fast::

    import eli_vib
    design = eli_vib.load("configs/eli-np-platform.yaml")
    eli_vib.modal(design).frequencies_hz   # the six frequencies [Hz]
"""

from __future__ import annotations

import importlib
from typing import Any

WHERE = {
    "load": "eli_vib.api._modal",
    "modal": "eli_vib.api._modal",
    "ModalRun": "eli_vib.api._modal",
    "sweep": "eli_vib.api._sweep",
    "SweepRun": "eli_vib.api._sweep",
    "operating": "eli_vib.api._operating",
    "OperatingRun": "eli_vib.api._operating",
    "check": "eli_vib.api._check",
    "CheckRun": "eli_vib.api._check",
    "simulate": "eli_vib.api._simulate",
    "SimulateRun": "eli_vib.api._simulate",
    "spectrum": "eli_vib.api._spectrum",
    "SpectrumRun": "eli_vib.api._spectrum",
    "seismic": "eli_vib.api._seismic",
    "SeismicRun": "eli_vib.api._seismic",
    "study": "eli_vib.api._study",
    "StudyRun": "eli_vib.api._study",
    "report": "eli_vib.api._report",
    "ReportRun": "eli_vib.api._report",
    "tune": "eli_vib.api._tune",
    "TuneRun": "eli_vib.api._tune",
    "random": "eli_vib.api._random",
    "RandomRun": "eli_vib.api._random",
}
"""Public name -> the module that defines it."""

__all__ = sorted(WHERE)


def __getattr__(name: str) -> Any:
    """Import a public function or result class on first use."""
    if name not in WHERE:
        raise AttributeError(f"module 'eli_vib.api' has no attribute {name!r}")
    return getattr(importlib.import_module(WHERE[name]), name)


def __dir__() -> list[str]:
    """The public names (for completion)."""
    return sorted(set(globals()) | set(WHERE))
