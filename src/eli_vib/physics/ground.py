"""Ground-borne vibration: band RMS velocity of a body point under floor vibration.

The floor moves rigidly, one incoherent translation per ground axis, with a
given RMS velocity in each one-third-octave band. The point's band RMS
velocity follows from the transmissibility of the shared response model,
integrated over each band with pieces cut around every resonance (so that a
lightly damped resonance inside a band is resolved whatever its damping).
See ``docs/checks.md``.

References
----------
.. [1] C. G. Gordon, "Generic vibration criteria for vibration-sensitive
   equipment", Proc. SPIE 3786 (1999): one-third-octave RMS velocity, each
   direction checked separately.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from eli_vib.physics.arrays import sorted_unique
from eli_vib.physics.criteria import band_response_rms
from eli_vib.physics.frf import ResponseModel
from eli_vib.physics.rigid_body import point_displacement, point_transform

FloatArray = npt.NDArray[np.float64]

GROUND_N_SUB = 64
"""Trapezoid points per piece of a band in the band-integrated ground check."""


CORE_HALF_WIDTH = 4.0
"""Half-width of a resonance's finely cut core, in half-power half-widths."""


CORE_PIECES = 32
"""Pieces the core ``f_n +- CORE_HALF_WIDTH * gamma`` is cut into."""


UNDAMPED_PARTICIPATION_TOL = 1e-9
"""An undamped mode counts as excited when its static transmissibility share
``|(G Phi_j)_a (Phi_j^T K e_g)| / omega_j^2`` exceeds this [-]."""


@dataclass(frozen=True)
class BandVelocity:
    """Band RMS velocity of a point, per point axis and band.

    Attributes
    ----------
    velocity_rms : ndarray, shape (n_point_axes, n_bands)
        Point RMS velocity [m/s]; inf where an undamped resonance makes it
        unbounded.
    undamped_mode : ndarray of int, shape (n_point_axes, n_bands)
        0-based index of the undamped mode that makes the band unbounded,
        -1 where the band is bounded.
    undamped_hz : ndarray, shape (n_point_axes, n_bands)
        Its natural frequency [Hz] (nan where bounded).
    """

    velocity_rms: FloatArray
    undamped_mode: npt.NDArray[np.intp]
    undamped_hz: FloatArray


def band_velocity_rms(
    model: ResponseModel,
    stiffness: np.ndarray,
    r: np.ndarray,
    ground_rms: dict[int, FloatArray],
    centre_hz: FloatArray,
    lower_hz: FloatArray,
    upper_hz: FloatArray,
    point_axes: Sequence[int],
    method: str = "band-integrated",
    n_sub: int = GROUND_N_SUB,
    cache: ResponseCache | None = None,
) -> BandVelocity:
    """RMS velocity of a point per one-third-octave band under ground input.

    For a unit floor translation along ground axis ``g`` the body's
    displacement ``Q`` follows from ``model.response``, and the point's
    displacement along axis ``a`` is ``T_ag = (G(r) Q)_a``. Floor and point
    velocities are both ``i omega`` times the displacements, so ``T_ag`` is
    also the velocity transmissibility. Ground axes are incoherent::

        v_a = sqrt(sum_g band_response_rms(|T_ag|², ..., v_g)²)

    For ``"band-integrated"`` each band is cut into pieces around every
    damped natural frequency; for ``"band-centre"`` ``|T_ag|`` is taken at
    the exact band centre. An undamped mode inside a band (edges included)
    that the ground axis excites and the point axis sees makes that band
    unbounded (inf), for either method.

    Parameters
    ----------
    model : ResponseModel
        Response model of the platform.
    stiffness : ndarray, shape (6, 6)
        Stiffness matrix [N/m, N m/rad] (floor forcing of undamped modes).
    r : ndarray, shape (3,)
        Point relative to the CM [m].
    ground_rms : dict of int to ndarray, shape (n_bands,)
        Per ground axis (0, 1, 2 for x, y, z): floor RMS velocity per band
        [m/s].
    centre_hz, lower_hz, upper_hz : ndarray, shape (n_bands,)
        Exact centre and edges of each band [Hz].
    point_axes : sequence of int
        Point velocity directions (0, 1, 2), each reported separately.
    method : {"band-integrated", "band-centre"}
        How a band's response is found.
    n_sub : int
        Trapezoid points per piece (band-integrated), >= 2.
    cache : dict, optional
        Responses already computed for this model (shared by the checks of
        one analysis: the same bands cost one evaluation per ground axis).

    Returns
    -------
    BandVelocity
    """
    exact, lower, upper = centre_hz, lower_hz, upper_hz
    n_bands, n_axes = exact.size, len(point_axes)
    natural = np.asarray(model.omega_n / (2.0 * np.pi), dtype=float)
    gamma = _half_widths_hz(model)
    v2 = np.zeros((n_axes, n_bands))
    store: ResponseCache = {} if cache is None else cache
    pieces: Pieces | None = None
    if method != "band-centre":
        # The pieces depend on the bands and the modes only: cut them once for
        # every axis pair (and every check of the same bands).
        key = ("pieces", lower.tobytes(), upper.tobytes())
        cached = store.get(key)
        if cached is None:
            pieces = _pieces(lower, upper, natural, gamma)
            store[key] = pieces
        else:
            pieces = cached
    for g, level in ground_rms.items():
        for ia, a in enumerate(point_axes):
            t2 = _transmissibility_sq(model, r, g, a, store)
            with np.errstate(invalid="ignore", over="ignore"):
                if method == "band-centre":
                    v = band_response_rms(t2, exact, lower, upper, level, "band-centre")
                else:
                    assert pieces is not None
                    v = _band_mean_t2_rms(t2, lower, upper, pieces, level, n_sub)
            # A zero ground level gives zero response, even where |T| is
            # infinite (0 * inf would be nan).
            v = np.where(level > 0, v, 0.0)
            with np.errstate(over="ignore"):
                v2[ia] += v**2

    # Undamped resonances: D_jj = 0 and no loss factor (D is positive
    # semi-definite, so such a mode is coupled to no other by damping).
    undamped_mode = np.full((n_axes, n_bands), -1, dtype=np.intp)
    undamped_hz = np.full((n_axes, n_bands), np.nan)
    kphi = model.shapes.T @ np.asarray(stiffness, dtype=float)
    for j in range(natural.size):
        if model.rigid[j] or gamma[j] > 0 or natural[j] <= 0:
            continue
        in_band = (lower <= natural[j]) & (natural[j] <= upper)
        if not in_band.any():
            continue
        seen = point_transform(r) @ model.shapes[:, j]  # (3,) per modal unit
        for g, level in ground_rms.items():
            force = kphi[j, g]  # Phi_j^T K e_g
            excited = in_band & (level > 0)
            for ia, a in enumerate(point_axes):
                share = abs(seen[a] * force) / model.omega_n[j] ** 2
                if share <= UNDAMPED_PARTICIPATION_TOL:
                    continue
                hit = excited & (undamped_mode[ia] < 0)
                undamped_mode[ia, hit] = j
                undamped_hz[ia, hit] = natural[j]
    velocity = np.sqrt(v2)
    velocity[undamped_mode >= 0] = np.inf
    return BandVelocity(velocity, undamped_mode, undamped_hz)


def _half_widths_hz(model: ResponseModel) -> FloatArray:
    """Half-power half-width ``gamma_j = zeta_eff f_j`` of each mode [Hz].

    ``zeta_eff = D_jj / (2 omega_j) + eta / 2`` from the modal damping
    ``D`` and the loss factor; 0 for free and undamped modes.
    """
    w = model.omega_n
    eta = np.where(w > 0, model.kstar.imag / np.where(w > 0, w**2, 1.0), 0.0)
    d = np.diag(model.damping)
    zeta = np.where(w > 0, d / np.where(w > 0, 2.0 * w, 1.0), 0.0) + eta / 2.0
    return np.asarray(np.where(model.rigid, 0.0, zeta * w / (2.0 * np.pi)))


def _breakpoints(
    lower: float, upper: float, natural_hz: FloatArray, gamma_hz: FloatArray
) -> FloatArray:
    """Edges of the pieces one band is integrated over [Hz].

    Around each damped mode: ``CORE_PIECES`` equal pieces across ``f_n +-
    CORE_HALF_WIDTH gamma``, then pieces doubling in width away from
    ``f_n`` (edges ``f_n +- CORE_HALF_WIDTH gamma 2^k``), so that every
    piece is narrow compared with its distance from the peak. Around an
    undamped mode (outside the band, else the band is unbounded) the
    doubling starts from its distance to the band. Only edges inside the
    band are kept; the band edges are always edges.
    """
    edges = [np.array([lower, upper])]
    for fn, gamma in zip(natural_hz, gamma_hz, strict=True):
        if fn <= 0:
            continue
        if gamma > 0:
            base = CORE_HALF_WIDTH * gamma
            edges.append(
                fn
                + gamma
                * np.linspace(-CORE_HALF_WIDTH, CORE_HALF_WIDTH, CORE_PIECES + 1)
            )
        else:
            base = max(lower - fn, fn - upper)
            if base <= 0:
                continue  # undamped inside the band: unbounded, not integrated
        far = max(abs(upper - fn), abs(fn - lower))
        n_double = max(0, math.ceil(math.log2(far / base))) if far > base else 0
        tail = base * 2.0 ** np.arange(1, n_double + 1)
        edges += [fn - tail, fn + tail]
    e = sorted_unique(np.concatenate(edges))
    return np.asarray(e[(e >= lower) & (e <= upper)], dtype=np.float64)


Pieces = tuple[FloatArray, FloatArray, npt.NDArray[np.intp]]


def _pieces(
    lower: FloatArray,
    upper: FloatArray,
    natural_hz: FloatArray,
    gamma_hz: FloatArray,
) -> Pieces:
    """Edges (lo, hi) of the pieces of every band, and the band of each."""
    lo_list, hi_list, owner = [], [], []
    for b, (fl, fu) in enumerate(zip(lower, upper, strict=True)):
        e = _breakpoints(float(fl), float(fu), natural_hz, gamma_hz)
        keep = e[1:] > e[:-1]
        lo_list.append(e[:-1][keep])
        hi_list.append(e[1:][keep])
        owner.append(np.full(int(keep.sum()), b))
    return np.concatenate(lo_list), np.concatenate(hi_list), np.concatenate(owner)


def _band_mean_t2_rms(
    t2: Callable[[FloatArray], npt.ArrayLike],
    lower: FloatArray,
    upper: FloatArray,
    pieces: Pieces,
    ground_rms: FloatArray,
    n_sub: int,
) -> FloatArray:
    """Band-integrated response per band with resonance-aware pieces.

    The mean of ``|T|²`` over a band is the width-weighted mean over its
    pieces (:func:`_pieces`); each piece goes through
    :func:`band_response_rms` (trapezoid on ``n_sub`` log-spaced points)
    with unit ground level.
    """
    lo, hi, who = pieces
    piece = band_response_rms(
        t2, np.sqrt(lo * hi), lo, hi, np.ones_like(lo), "band-integrated", n_sub
    )
    weighted = (hi - lo) * piece**2  # integral of |T|^2 over each piece
    mean_t2 = np.bincount(who, weights=weighted, minlength=lower.size) / (upper - lower)
    return np.asarray(ground_rms * np.sqrt(mean_t2), dtype=float)


ResponseCache = dict[tuple[Any, ...], Any]
"""Body response to a unit floor translation, by (ground axis, frequencies):
the same for every point, axis and check of one response model."""


def _transmissibility_sq(
    model: ResponseModel,
    r: FloatArray,
    ground_axis: int,
    point_axis: int,
    cache: ResponseCache | None = None,
) -> Callable[[FloatArray], FloatArray]:
    """``|T_ag(f)|²``: point motion along ``a`` per unit floor motion along ``g``."""
    unit = np.zeros(6)
    unit[ground_axis] = 1.0
    store: ResponseCache = {} if cache is None else cache

    def t2(f_hz: FloatArray) -> FloatArray:
        f = np.ascontiguousarray(f_hz, dtype=float)
        fkey = f.tobytes()
        key = (ground_axis, fkey)
        q = store.get(key)
        if q is None:
            q = model.response(2.0 * np.pi * f.ravel(), ground=unit)
            store[key] = q
        # the point's motion, once for its three axes
        ukey = ("u", ground_axis, fkey, np.asarray(r, dtype=float).tobytes())
        u = store.get(ukey)
        if u is None:
            u = np.abs(point_displacement(q, r)) ** 2
            store[ukey] = u
        return np.asarray(u[:, point_axis], dtype=float).reshape(f.shape)

    return t2
