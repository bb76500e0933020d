"""The support models beyond linear springs: levelled air springs, elastomer tables.

Solver-ready, no pydantic, SI units. :mod:`eli_vib.design` re-exports these on
first use: a platform on plain springs never defines them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class AirSprings:
    """The levelled air springs among a platform's supports.

    Each air spring belongs to one levelling valve; the springs of one valve
    share their air (one pressure). An air spring given no ``levelling`` has
    a valve of its own, named after the support. Arrays are per air spring,
    in the order of ``index``.

    Attributes
    ----------
    index : tuple of int, length n_air
        Which supports are air springs.
    area : ndarray, shape (n_air,)
        Effective area [m^2].
    volume : ndarray, shape (n_air,)
        Air volume (spring and reservoir) [m^3].
    polytropic : ndarray, shape (n_air,)
        Polytropic exponent [-] (1.4 adiabatic, 1 isothermal).
    pendulum_length : ndarray, shape (n_air,)
        Length of the pendulum (horizontal) stage [m]; 0 where none.
    valve : tuple of int, length n_air
        Index into ``valves`` of each air spring's valve.
    valves : tuple of str
        Valve names, in order of first appearance.
    atmosphere_pa : float
        Atmospheric pressure [Pa] (absolute pressure = gauge + this).
    """

    index: tuple[int, ...]
    area: np.ndarray
    volume: np.ndarray
    polytropic: np.ndarray
    pendulum_length: np.ndarray
    valve: tuple[int, ...]
    valves: tuple[str, ...]
    atmosphere_pa: float = 101325.0


@dataclass(frozen=True, eq=False)
class StiffnessTable:
    """Frequency-dependent stiffness of an elastomer support.

    The complex stiffness along each of ``axes`` is
    ``k_static ratio(f) (1 + i loss(f))``, interpolated log-log in f and
    held constant beyond the ends of the table.

    Attributes
    ----------
    support : int
        Index of the support.
    axes : tuple of int
        Own axes (0 x, 1 y, 2 z) the table applies to.
    frequency_hz : ndarray, shape (m,)
        Ascending frequencies [Hz].
    ratio : ndarray, shape (m,)
        Dynamic-to-static stiffness ratio [-].
    loss : ndarray, shape (m,)
        Loss factor [-].
    """

    support: int
    axes: tuple[int, ...]
    frequency_hz: np.ndarray
    ratio: np.ndarray
    loss: np.ndarray
