"""Design-code elastic response spectra: EN 1998-1 (Eurocode 8) and P100-1/2013.

Every code spectrum here has the same four branches (EN 1998-1 eqs.
(3.2)-(3.5) and (3.8)-(3.11); P100-1/2013 eqs. (3.2)-(3.3) with its
normalised spectrum beta(T)), with a peak ground acceleration ``a``, a soil
factor ``S``, corner periods ``TB <= TC <= TD``, a plateau amplification
``beta0`` (2.5 horizontal, 3.0 vertical) and the damping correction ``eta``::

    0  <= T <= TB:  Se = a S (1 + T / TB (eta beta0 - 1))
    TB <= T <= TC:  Se = a S eta beta0
    TC <= T <= TD:  Se = a S eta beta0 TC / T
    TD <= T:        Se = a S eta beta0 TC TD / T^2

EN 1998-1 defines the elastic spectrum up to T = 4 s (beyond it, its Annex
A); the last branch is continued past 4 s, and :func:`beyond_code_range`
says which periods that concerns. The parameters and their sources are in
``docs/seismic.md``; every one of them can be overridden.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from eli_vib.physics.arrays import FloatArray

EC8_HORIZONTAL: dict[int, dict[str, tuple[float, float, float, float]]] = {
    # EN 1998-1:2004 Table 3.2 (type 1) and Table 3.3 (type 2): S, TB, TC, TD
    1: {
        "A": (1.00, 0.15, 0.40, 2.0),
        "B": (1.20, 0.15, 0.50, 2.0),
        "C": (1.15, 0.20, 0.60, 2.0),
        "D": (1.35, 0.20, 0.80, 2.0),
        "E": (1.40, 0.15, 0.50, 2.0),
    },
    2: {
        "A": (1.00, 0.05, 0.25, 1.2),
        "B": (1.35, 0.05, 0.25, 1.2),
        "C": (1.50, 0.10, 0.25, 1.2),
        "D": (1.80, 0.10, 0.30, 1.2),
        "E": (1.60, 0.05, 0.25, 1.2),
    },
}
"""Soil factor and corner periods [s] by spectrum type and ground type."""

EC8_VERTICAL: dict[int, tuple[float, float, float, float]] = {
    # EN 1998-1:2004 Table 3.4 (recommended values): avg / ag, TB, TC, TD
    1: (0.90, 0.05, 0.15, 1.0),
    2: (0.45, 0.05, 0.15, 1.0),
}
"""Vertical-to-horizontal ground acceleration and corner periods [s]."""

EC8_CODE_RANGE_S = 4.0
"""EN 1998-1 gives the elastic spectrum (3.2)-(3.5) up to this period [s]."""

P100_CORNERS: dict[float, tuple[float, float]] = {
    # P100-1/2013 Table 3.1: TC -> (TB, TD); TB = 0.2 TC
    0.7: (0.14, 3.0),
    1.0: (0.20, 3.0),
    1.6: (0.32, 2.0),
}
"""Corner periods [s] of the Romanian code by its control period TC [s]."""

P100_BETA0 = 2.5
"""P100-1/2013 plateau amplification of the horizontal spectrum (5 %)."""
P100_VERTICAL = (0.7, 0.1, 0.45, 3.0)
"""P100-1/2013 3.1.2: avg = 0.7 ag, TBv = 0.1 TCv, TCv = 0.45 TC, TDv = TD,
beta0v = 3.0 (as avg ratio, TBv/TCv, TCv/TC, beta0v)."""

HORIZONTAL_BETA0 = 2.5
VERTICAL_BETA0 = 3.0
ETA_MIN = 0.55
"""Lower bound of the damping correction (EN 1998-1 (3.6))."""


def damping_correction(zeta: npt.ArrayLike) -> FloatArray:
    """``eta = sqrt(10 / (5 + xi)) >= 0.55``, ``xi`` in percent (EN 1998-1 (3.6)).

    Parameters
    ----------
    zeta : array_like
        Viscous damping ratio [-] (0.05 for 5 %).
    """
    xi = 100.0 * np.asarray(zeta, dtype=float)
    return np.asarray(np.maximum(np.sqrt(10.0 / (5.0 + xi)), ETA_MIN), dtype=float)


@dataclass(frozen=True)
class CodeSpectrum:
    """An elastic spectrum of the four-branch code shape.

    Attributes
    ----------
    a_m_s2 : float
        Design ground acceleration of the spectrum [m/s^2] (``ag``, or ``avg``
        for a vertical spectrum), importance factor included.
    s : float
        Soil factor [-] (1 for a vertical spectrum and for P100).
    tb_s, tc_s, td_s : float
        Corner periods [s].
    beta0 : float
        Plateau amplification at 5 % damping [-].
    """

    a_m_s2: float
    s: float
    tb_s: float
    tc_s: float
    td_s: float
    beta0: float = HORIZONTAL_BETA0

    def __post_init__(self) -> None:
        if not (0.0 < self.tb_s <= self.tc_s <= self.td_s):
            raise ValueError(
                f"corner periods must be 0 < TB <= TC <= TD (got {self.tb_s:g}, "
                f"{self.tc_s:g}, {self.td_s:g} s)"
            )

    def sa(self, period_s: npt.ArrayLike, zeta: npt.ArrayLike = 0.05) -> FloatArray:
        """Elastic spectral acceleration ``Se(T)`` [m/s^2] at damping ``zeta``.

        Parameters
        ----------
        period_s : array_like
            Periods [s], >= 0.
        zeta : array_like
            Damping ratio [-] of each period (broadcast), for ``eta``.
        """
        t = np.asarray(period_s, dtype=float)
        eta = damping_correction(zeta)
        top = self.a_m_s2 * self.s * eta * self.beta0
        t_safe = np.where(t > 0, t, 1.0)
        rise = self.a_m_s2 * self.s * (1.0 + t / self.tb_s * (eta * self.beta0 - 1.0))
        out = np.where(
            t <= self.tb_s,
            rise,
            np.where(
                t <= self.tc_s,
                top,
                np.where(
                    t <= self.td_s,
                    top * self.tc_s / t_safe,
                    top * self.tc_s * self.td_s / t_safe**2,
                ),
            ),
        )
        return np.asarray(out, dtype=float)


def ec8(
    ag_m_s2: float, spectrum_type: int, ground: str, *, vertical: bool = False
) -> CodeSpectrum:
    """The EN 1998-1 elastic spectrum of a ground and spectrum type.

    Parameters
    ----------
    ag_m_s2 : float
        Design ground acceleration on type A ground, ``ag = gamma_I agR``
        [m/s^2].
    spectrum_type : {1, 2}
        Type 1 (large, distant events) or 2 (Ms <= 5.5).
    ground : {"A", "B", "C", "D", "E"}
        Ground type (Table 3.1).
    vertical : bool
        The vertical spectrum (Table 3.4: ``avg``, no soil factor, beta0 = 3).
    """
    if vertical:
        ratio, tb, tc, td = EC8_VERTICAL[spectrum_type]
        return CodeSpectrum(ratio * ag_m_s2, 1.0, tb, tc, td, VERTICAL_BETA0)
    s, tb, tc, td = EC8_HORIZONTAL[spectrum_type][ground]
    return CodeSpectrum(ag_m_s2, s, tb, tc, td, HORIZONTAL_BETA0)


def p100(ag_m_s2: float, tc_s: float, *, vertical: bool = False) -> CodeSpectrum:
    """The P100-1/2013 elastic spectrum for a control period ``TC``.

    Parameters
    ----------
    ag_m_s2 : float
        Design peak ground acceleration [m/s^2] (importance factor included).
    tc_s : {0.7, 1.0, 1.6}
        Control (corner) period of the site [s] (Fig. 3.2 of the code).
    vertical : bool
        The vertical spectrum (3.1.2).
    """
    tb, td = P100_CORNERS[tc_s]
    if vertical:
        ratio, tb_over_tc, tc_over_tc, beta0v = P100_VERTICAL
        tcv = tc_over_tc * tc_s
        return CodeSpectrum(ratio * ag_m_s2, 1.0, tb_over_tc * tcv, tcv, td, beta0v)
    return CodeSpectrum(ag_m_s2, 1.0, tb, tc_s, td, P100_BETA0)


def beyond_code_range(period_s: npt.ArrayLike) -> np.ndarray:
    """Periods beyond the range the code spectra are written for (> 4 s)."""
    return np.asarray(period_s, dtype=float) > EC8_CODE_RANGE_S


@dataclass(frozen=True)
class TableSpectrum:
    """A spectrum given as a table of ``(T, Sa)``, linear in between.

    Attributes
    ----------
    periods_s : ndarray
        Strictly increasing periods [s].
    sa_m_s2 : ndarray
        Spectral acceleration at each [m/s^2], for ``damping``.
    damping : float
        The damping ratio the table is for [-] (5 % unless said).
    """

    periods_s: FloatArray
    sa_m_s2: FloatArray
    damping: float = 0.05

    def sa(self, period_s: npt.ArrayLike, zeta: npt.ArrayLike = 0.05) -> FloatArray:
        """``Sa(T)`` [m/s^2], corrected from the table's damping to ``zeta``.

        The correction is the ratio of EN 1998-1 factors
        ``eta(zeta) / eta(damping)``, applied to the whole ordinate.

        Raises
        ------
        ValueError
            For a period outside the table (never extrapolated).
        """
        t = np.asarray(period_s, dtype=float)
        lo, hi = float(self.periods_s[0]), float(self.periods_s[-1])
        if np.any((t < lo) | (t > hi)):
            bad = float(t[(t < lo) | (t > hi)].ravel()[0])
            raise ValueError(
                f"a period of {bad:.4g} s is outside the spectrum's {lo:g} to {hi:g} s"
            )
        ratio = damping_correction(zeta) / damping_correction(self.damping)
        return np.asarray(np.interp(t, self.periods_s, self.sa_m_s2) * ratio)
