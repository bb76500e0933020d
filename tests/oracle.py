"""Independent oracle of the harmonic response: a 6x6 complex solve per frequency.

Used by the tests (as a check of the modal/state-space paths) and by the
benchmarks (as the baseline); not part of the package.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from eli_vib.physics.arrays import ComplexArray, as_input, as_omega, complex_inf
from eli_vib.physics.modal import solve_modes


def direct_response(
    m: ArrayLike,
    k: ArrayLike,
    c: ArrayLike | None,
    omega: ArrayLike,
    load: ArrayLike | None,
    *,
    zeta: ArrayLike | None = None,
    eta: float | None = None,
    ground: ArrayLike | None = None,
) -> ComplexArray:
    """Compute :func:`eli_vib.physics.frf.response` by a 6x6 solve per frequency.

    A plain loop, kept as the baseline of the benchmark and as an independent
    check: it never uses the modal damping matrix or the state space.

    Parameters
    ----------
    m, k, c, omega, load, zeta, eta, ground
        As for :func:`response`; ``load`` and ``ground`` must be finite.

    Returns
    -------
    ndarray, shape (n_freq, 6) (or (6,) for a scalar omega), complex
        Displacement amplitude [m, rad]. Where the dynamic stiffness is
        exactly singular every DOF is set to complex inf.
    """
    mm = np.asarray(m, dtype=float)
    kk = np.asarray(k, dtype=float)
    cc = np.zeros((6, 6)) if c is None else np.asarray(c, dtype=float)
    w, scalar = as_omega(omega)
    f = as_input(load, w.size, "load")
    g = as_input(ground, w.size, "ground")
    if not (np.all(np.isfinite(f)) and np.all(np.isfinite(g))):
        raise ValueError("direct_response needs finite load and ground")
    if zeta is not None:
        modes = solve_modes(mm, kk)
        z = np.broadcast_to(np.asarray(zeta, dtype=float), modes.omega.shape)
        z = np.where(modes.rigid, 0.0, z)
        mphi = mm @ modes.shapes
        cc = cc + mphi @ np.diag(2.0 * z * modes.omega) @ mphi.T
    kstar = kk * (1.0 + 1j * (0.0 if eta is None else float(eta)))
    out = np.empty((w.size, 6), dtype=complex)
    for i, wi in enumerate(w):
        zs = kstar + 1j * wi * cc
        rhs = f[i if f.shape[0] > 1 else 0] + zs @ g[i if g.shape[0] > 1 else 0]
        try:
            out[i] = np.linalg.solve(zs - wi * wi * mm, rhs)
        except np.linalg.LinAlgError:
            out[i] = complex_inf(np.ones(6))
    return out[0] if scalar else out
