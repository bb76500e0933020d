"""Pydantic models of the ``simulate:`` and ``random:`` sections of a platform file.

Fields, docstrings and validation rules only, as in :mod:`eli_vib.config.models`
(which re-exports every model here). Most files have neither section: this
module is imported only when one is validated (``PlatformCore`` names the two
sections' models by module and name, and their validators are built on first
use), or for the limits' PSD and the schema, so that a ``modal`` never
defines these seven models (start-up time).

Ruff cannot tell that ``Strict`` is a pydantic model across modules (pydantic
copies a mutable default per instance): hence its ``noqa: RUF012``.
"""

# isort: split
from typing import Annotated, Literal

from pydantic import Field, model_validator

from eli_vib.config.bounds import MAX_RECORD_SCALE
from eli_vib.config.models_base import Amplitude, PointRef, Strict

DofName = Literal["X", "Y", "Z", "phi_x", "phi_y", "phi_z"]
Seconds = Annotated[float, Field(gt=0, allow_inf_nan=False)]


class InitialConditions(Strict):
    """Initial state of ``eli-vib simulate``, about the static equilibrium."""

    displacement: dict[DofName, Amplitude] = {}  # noqa: RUF012
    """Per DOF [m, rad], e.g. ``{Z: 0.01, phi_x: 1.0e-3}``."""
    velocity: dict[DofName, Amplitude] = {}  # noqa: RUF012
    """Per DOF [m/s, rad/s]."""


class GroundRecordInput(Strict):
    """A floor acceleration record for ``eli-vib simulate``."""

    file: Annotated[str, Field(min_length=1)]
    """PEER ``.AT2`` or CSV (time, acceleration); a relative path is taken
    from the platform file's folder."""
    axis: DofName = "X"
    """The DOF the record moves the floor along."""
    scale: Annotated[
        float,
        Field(allow_inf_nan=False, ge=-MAX_RECORD_SCALE, le=MAX_RECORD_SCALE),
    ] = 1.0
    """Factor on the record's values."""
    units: Literal["g", "m/s2"] | None = None
    """Unit of the values (an ``.AT2`` file says g itself; a CSV is read in
    m/s^2 unless its header or this says g)."""


class PulseInput(Strict):
    """A force or torque pulse for ``eli-vib simulate``."""

    shape: Literal["half-sine", "rectangular", "triangular"]
    """Shape of the pulse in time."""
    force: Literal["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    """What the pulse is: a force [N] along an axis or a torque [N m]."""
    amplitude: Amplitude = 1.0
    """Peak value [N or N m]."""
    duration: Seconds
    """Length of the pulse [s]."""
    at: PointRef | None = None
    """Where a force acts: a name from ``points`` or ``[x, y, z]`` [m]; the
    CM when omitted."""


class SimulateSection(Strict):
    """Defaults of ``eli-vib simulate``; its flags override each entry."""

    initial: InitialConditions | None = None
    """Initial displacement and velocity (``--initial``,
    ``--initial-velocity``)."""
    ground: list[GroundRecordInput] = []  # noqa: RUF012
    """Floor acceleration records, one per axis (``--ground``)."""
    pulse: PulseInput | None = None
    """A load pulse (``--pulse``)."""
    duration: Seconds | None = None
    """Length of the run [s]; default the record plus five periods of the
    slowest mode (``--duration``)."""
    dt: Seconds | None = None
    """Time step [s]; default the record's, else 1/20 of the shortest period
    (``--dt``)."""


PsdUnit = Literal["g2/Hz", "(m/s2)2/Hz", "m2/s4/Hz", "N2/Hz"]


class PsdSpec(Strict):
    """A one-sided PSD: a CSV file or a table of breakpoints (log-log between)."""

    file: Annotated[str, Field(min_length=1)] | None = None
    """CSV with a header row, then frequency [Hz] and PSD columns (relative
    to this file)."""
    table: list[list[float]] | None = None
    """Breakpoints ``[[f_hz, psd], ...]``, frequencies increasing."""
    units: PsdUnit | None = None
    """``g2/Hz`` or ``(m/s2)2/Hz`` (``m2/s4/Hz``) for a floor acceleration,
    ``N2/Hz`` for a force; a CSV may say it in its header instead."""

    @model_validator(mode="after")
    def _one(self) -> "PsdSpec":
        if (self.file is None) == (self.table is None):
            raise ValueError("give exactly one of 'file' and 'table'")
        return self


class RandomInput(Strict):
    """One PSD input of ``eli-vib random``: a floor axis or a force at a point."""

    axis: Literal["X", "Y", "Z"] | None = None
    """Floor acceleration along this axis."""
    force: Literal["x", "y", "z"] | None = None
    """A force along this body axis (with ``at``)."""
    at: PointRef | None = None
    """Where the force acts: a name from ``points`` or ``[x, y, z]`` [m]; the
    CM when omitted."""
    psd: PsdSpec
    """Its PSD."""

    @model_validator(mode="after")
    def _one(self) -> "RandomInput":
        if (self.axis is None) == (self.force is None):
            raise ValueError("give exactly one of 'axis' and 'force'")
        if self.at is not None and self.force is None:
            raise ValueError("'at' is for a force")
        return self


class RandomSection(Strict):
    """Defaults of ``eli-vib random``; ``--psd`` flags replace the inputs."""

    inputs: Annotated[list[RandomInput], Field(min_length=1)]
    """Uncorrelated PSD inputs, one per floor axis and forces."""
    duration: Seconds | None = None
    """Duration of the peak factor [s] (``--duration``; default 3600)."""
