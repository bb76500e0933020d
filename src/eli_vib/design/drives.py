"""Solver-ready harmonic excitations (:class:`Drive`) and their construction.

No pydantic, SI units. :mod:`eli_vib.design` re-exports these on first use: a
``modal`` never defines them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eli_vib import AXES, DOF_NAMES


@dataclass(frozen=True, eq=False)
class Drive:
    """One solver-ready harmonic excitation.

    Attributes
    ----------
    kind : str
        ``force`` [N], ``torque`` [N m] or ``base`` (floor motion).
    index : int
        Axis 0-2 of a force or torque; DOF 0-5 of a floor motion.
    amplitude : complex
        Complex amplitude (phase included) in SI.
    r : ndarray or None
        Point of a force, from the CM [m]; None for the CM.
    base_input : str
        ``displacement``, ``velocity`` or ``acceleration`` (floor motion).
    label : str
        Short description for reports (``Fz at pump``).
    frequency_hz : float or None
        The excitation's operating frequency [Hz], if the file gives one
        (``sweep`` reports the response there too).
    unbalance : bool
        A component of a rotating unbalance: ``amplitude`` is ``U e^{i phi}``
        times its unit phasor [kg m] and the force is that times
        ``omega^2`` (:mod:`eli_vib.physics.unbalance`).
    speed_rpm : tuple of float or None
        An unbalance's speed range ``(low, high)`` [rev/min] (equal for one
        operating speed).
    """

    kind: str
    index: int
    amplitude: complex
    r: np.ndarray | None = None
    base_input: str = "displacement"
    label: str = ""
    frequency_hz: float | None = None
    unbalance: bool = False
    speed_rpm: tuple[float, float] | None = None

    @property
    def direction(self) -> str:
        """``Fx`` ... ``Mz`` for a force or torque, a DOF name for the floor."""
        if self.kind == "base":
            return DOF_NAMES[self.index]
        return ("F" if self.kind == "force" else "M") + AXES[self.index]


def unit_phasor(phase_deg: float) -> complex:
    """``exp(i phase)``, exact at multiples of 90 degrees (so 0 and 180 cancel)."""
    quarter, rest = divmod(float(phase_deg), 90.0)
    if rest == 0.0:
        return (1 + 0j, 1j, -1 + 0j, -1j)[int(quarter) % 4]
    return complex(np.exp(1j * np.radians(phase_deg)))


def make_drive(
    kind: str,
    index: int,
    amplitude: float = 1.0,
    phase_deg: float = 0.0,
    *,
    r: np.ndarray | None = None,
    point_name: str | None = None,
    base_input: str = "displacement",
    frequency_hz: float | None = None,
) -> Drive:
    """Build a :class:`Drive` with its label.

    Parameters
    ----------
    kind : {"force", "torque", "base"}
        What the drive is.
    index : int
        Axis 0-2 (force, torque) or DOF 0-5 (floor motion).
    amplitude : float
        Amplitude in SI [N, N m, m, m/s, m/s^2, rad ...].
    phase_deg : float
        Phase [deg].
    r : ndarray, optional
        Point of a force from the CM [m].
    point_name : str, optional
        Name of that point, for the label.
    base_input : str
        What ``amplitude`` of a floor motion gives.
    frequency_hz : float, optional
        The operating frequency [Hz].
    """
    if kind == "base":
        label = f"floor {DOF_NAMES[index]} {base_input}"
    else:
        name = ("F" if kind == "force" else "M") + AXES[index]
        where = point_name or (
            None if r is None else "[" + ", ".join(f"{v:g}" for v in r) + "]"
        )
        label = name + (f" at {where}" if where else " at the CM")
    amp = amplitude * unit_phasor(phase_deg)
    return Drive(kind, index, amp, r, base_input, label, frequency_hz)
