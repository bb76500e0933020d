"""Closed-form modes and forced response of the paper's symmetric platform.

The platform of the support-vibrations paper [1]_: a rigid body of mass ``m``
and principal moments ``J_x, J_y, J_z`` about its centre of mass (CM) on four
identical supports at ``(+-a, +-b, -h)`` with stiffness ``k_x, k_y, k_z``
each. Coordinates are the package's: origin at the CM, z up,
``q = [X, Y, Z, phi_x, phi_y, phi_z]``, a body point at ``r`` moves by
``[X, Y, Z] + phi x r``. The motion splits into the subsystems
``(X, phi_y)``, ``(Y, phi_x)``, ``Z`` and ``phi_z``.

The paper's formulas were re-derived from the Lagrangian with this
convention; where a printed equation is wrong the code uses the corrected
form and says so (``docs/paper-errata.md``). The derivations of the forced
cases the paper leaves out are in ``docs/closed-forms.md``.

With ``gravity=True`` (what :func:`from_system` passes for a platform with
``gravity_stiffness``) the load stiffness of the weight
(:mod:`eli_vib.physics.gravity`) enters exactly: the four supports carry
``W/4`` each a depth ``h`` under the CM, which adds ``-W h`` (``W = m g``) to
the rocking stiffnesses ``K[phi_x, phi_x]`` and ``K[phi_y, phi_y]`` and
nothing else. The paper's formulas (``gravity=False``, the default of the
functions here) are its idealisation, which leaves the weight out.
A squared pulsation that the weight makes negative is an unstable motion:
its pulsation is reported as 0 and its signed square (``p1_sq`` ...) is
negative (:data:`GRAVITY_KEYS`).

All functions are pure; pulsations are angular [rad/s].

References
----------
.. [1] "Analysis of the Support Vibrations For the ELI-NP System with Impact
   on the Human Body and Optoelectronic Equipment" (the support-vibrations
   paper), sections 2-3 and Table 1.
"""

from __future__ import annotations

import math

import numpy as np

from eli_vib import DOF_NAMES, STANDARD_GRAVITY
from eli_vib.design import System
from eli_vib.physics.rigid_body import matrices

MODAL_KEYS: tuple[str, ...] = (
    "p_X",
    "p_Y",
    "p_Z",
    "p_phi_x",
    "p_phi_y",
    "p_phi_z",
    "alpha_1",
    "alpha_2",
    "beta_1",
    "beta_2",
    "p1",
    "p2",
    "p3",
    "p4",
    "p5",
    "p6",
    "mu1",
    "mu2",
    "mu3",
    "mu4",
)
"""Keys of :func:`symmetric_modal`'s result from the paper, in its order."""

GRAVITY_KEYS: tuple[str, ...] = (
    "weight_h",
    "load_factor",
    "p1_sq",
    "p2_sq",
    "p3_sq",
    "p4_sq",
    "p5_sq",
    "p6_sq",
)
"""Keys :func:`symmetric_modal` adds after :data:`MODAL_KEYS`: the load
stiffness ``W h`` taken off each rocking stiffness [N m/rad] (0 without
gravity), the load factor ``4 kz min(a, b)^2 / (W h)`` (the multiple of the
weight at which the platform tips; ``inf`` where the weight does not
overturn it) and the signed squares of ``p1 ... p6`` [rad^2/s^2] (negative:
an unstable motion, whose pulsation is reported as 0)."""

LOADS: tuple[str, ...] = ("Mx", "My", "Mz", "Fx", "Fy", "Fz")
"""Harmonic loads at the CM that :func:`symmetric_forced` accepts."""

MATCH_RTOL = 1e-9
"""Relative tolerance for :func:`from_system` to accept a system's inertia
tensor as diagonal and its stiffness matrix as the paper's eq. (3); loose
enough for support axes built from rotation angles (``cos(pi) = -1`` but
``sin(pi) = 1.2e-16``), tight enough to reject any real asymmetry."""


def _check(
    mass: float,
    jx: float,
    jy: float,
    jz: float,
    geometry: tuple[float, ...],
    k: tuple[float, ...],
) -> None:
    """Raise ``ValueError`` for inputs outside the model's domain."""
    for name, value in zip(("a", "b", "h"), geometry, strict=True):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
    for name, value in (("mass", mass), ("jx", jx), ("jy", jy), ("jz", jz)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be finite and positive, got {value!r}")
    for name, value in zip(("kx", "ky", "kz"), k, strict=True):
        if not (math.isfinite(value) and value >= 0.0):
            raise ValueError(f"{name} must be finite and non-negative, got {value!r}")


def _pair(
    d11: float, d22: float, d12: float, d21: float, coupling: float, product: float
) -> tuple[float, float, float | None, float | None]:
    """Eigenvalues and eigenvector ratios of a 2x2 dynamic matrix ``D``.

    Parameters
    ----------
    d11, d22 : float
        Diagonal of ``D = A^-1 C``: the squared uncoupled pulsations
        [rad^2/s^2]; ``d11 >= 0`` (a translation), ``d22`` negative where the
        weight overturns the rocking.
    d12, d21 : float
        Off-diagonal of ``D`` (``d12 d21 >= 0`` for this platform).
    coupling : float
        ``2 sqrt(d12 d21)``, passed in cancellation-free form [rad^2/s^2].
    product : float
        ``det D = d11 d22 - d12 d21`` in cancellation-free form [rad^4/s^4].

    Returns
    -------
    lam1, lam2 : float
        Squared pulsations, ``lam1 <= lam2`` [rad^2/s^2]; ``lam2 >= 0``,
        ``lam1`` negative for an unstable motion.
    mu1, mu2 : float or None
        ``v_2 / v_1`` of each eigenvector ``[1, mu]``; ``None`` where the
        eigenvector has no first component (uncoupled rotational mode) or is
        not unique (uncoupled and ``d11 == d22``).
    """
    delta = d22 - d11
    # Discriminant sqrt((d11 - d22)^2 + 4 d12 d21) of eqs. (18), (29); hypot
    # avoids overflow and keeps full relative accuracy.
    root = math.hypot(delta, coupling)
    if d22 >= 0.0:
        # Larger root of eqs. (18), (29): a sum of non-negative terms.
        lam2 = 0.5 * (d11 + d22 + root)
    else:
        # The weight made the rocking term negative (d11 >= 0 always): the
        # same root as d11 + (root + delta) / 2, with root + delta =
        # coupling^2 / (root - delta), all terms non-negative (no
        # cancellation); coupling / (root - delta) <= 1 (no overflow).
        lam2 = d11 + 0.5 * coupling * (coupling / (root - delta))
    # Smaller root as (product of roots) / (larger root), eqs. (15), (26);
    # lam2 >= d11 >= 0, and lam2 = 0 only uncoupled with d11 = 0, where the
    # other root is d22 (<= 0).
    lam1 = product / lam2 if lam2 > 0.0 else d11 + d22
    if d12 == 0.0 or d21 == 0.0:
        # Uncoupled (h = 0 or k_x = 0): v = [1, 0] for the translation,
        # [0, 1] (ratio undefined) for the rotation.
        if delta > 0.0:
            return lam1, lam2, 0.0, None
        if delta < 0.0:
            return lam1, lam2, None, 0.0
        return lam1, lam2, None, None
    # mu = (p^2 - d11) / d12, eqs. (21)-(22) and (32)-(33), corrected: see
    # docs/paper-errata.md. Of the two equivalent forms (p^2 - d11)/d12 and
    # d21/(p^2 - d22) each branch takes the one free of cancellation.
    if delta < 0.0:
        mu1 = (delta - root) / (2.0 * d12)
    else:
        mu1 = -2.0 * d21 / (delta + root)
    if delta > 0.0:
        mu2 = (delta + root) / (2.0 * d12)
    else:
        mu2 = 2.0 * d21 / (root - delta)
    return lam1, lam2, mu1 + 0.0, mu2 + 0.0


def _squares(
    mass: float,
    jx: float,
    jy: float,
    jz: float,
    a: float,
    b: float,
    h: float,
    kx: float,
    ky: float,
    kz: float,
    gravity: bool = False,
) -> dict[str, float | None]:
    """Squared pulsations, coupling terms and ratios (see symmetric_modal)."""
    _check(mass, jx, jy, jz, (a, b, h), (kx, ky, kz))
    # The load stiffness of the weight: -W h on each rocking term (module doc).
    g_h = STANDARD_GRAVITY * h if gravity else 0.0  # W h / m [m^2/s^2]
    # Table 1, uncoupled pulsations (squared) [rad^2/s^2].
    p_x2 = 4.0 * kx / mass  # Eq. (17) notation, p_X = 2 sqrt(k_x / m)
    p_y2 = 4.0 * ky / mass  # Eq. (28) notation, p_Y = 2 sqrt(k_y / m)
    p_z2 = 4.0 * kz / mass  # Eq. (35)
    # Eq. (28) notation, with gravity (4 (b^2 k_z + h^2 k_y) - W h) / J_x
    p_phix2 = 4.0 * (b * b * kz + h * h * ky) / jx - mass * g_h / jx
    # Eq. (17) notation, with gravity (4 (h^2 k_x + a^2 k_z) - W h) / J_y
    p_phiy2 = 4.0 * (h * h * kx + a * a * kz) / jy - mass * g_h / jy
    p_phiz2 = 4.0 * (a * a * ky + b * b * kx) / jz  # Eq. (37)
    # Table 1, coupling terms (the paper's definitions and signs).
    alpha_1 = -4.0 * h * kx / mass
    alpha_2 = -4.0 * h * kx / jy
    beta_1 = -4.0 * h * ky / mass
    beta_2 = -4.0 * h * ky / jx
    # (X, phi_y): D_1 of eq. (13), d12 = alpha_1, d21 = alpha_2.
    lam1, lam2, mu1, mu2 = _pair(
        p_x2,
        p_phiy2,
        alpha_1,
        alpha_2,
        # 2 sqrt(alpha_1 alpha_2), eq. (18)
        8.0 * abs(h) * kx / math.sqrt(mass * jy),
        # p_X^2 p_phi_y^2 - alpha_1 alpha_2 = 16 a^2 k_x k_z / (m J_y), eq. (15);
        # with gravity 4 k_x (4 a^2 k_z - W h) / (m J_y)
        16.0 * a * a * kx * kz / (mass * jy) - 4.0 * kx * g_h / jy,
    )
    # (Y, phi_x): D_2 of eq. (24), corrected: d12 = -beta_1, d21 = -beta_2
    # (see docs/paper-errata.md).
    lam3, lam4, mu3, mu4 = _pair(
        p_y2,
        p_phix2,
        -beta_1,
        -beta_2,
        # 2 sqrt(beta_1 beta_2), eq. (29)
        8.0 * abs(h) * ky / math.sqrt(mass * jx),
        # p_Y^2 p_phi_x^2 - beta_1 beta_2 = 16 b^2 k_y k_z / (m J_x), eq. (26);
        # with gravity 4 k_y (4 b^2 k_z - W h) / (m J_x)
        16.0 * b * b * ky * kz / (mass * jx) - 4.0 * ky * g_h / jx,
    )
    return {
        "p_X2": p_x2,
        "p_Y2": p_y2,
        "p_Z2": p_z2,
        "p_phi_x2": p_phix2,
        "p_phi_y2": p_phiy2,
        "p_phi_z2": p_phiz2,
        "alpha_1": alpha_1 + 0.0,  # + 0.0 turns -0.0 (h = 0) into 0.0
        "alpha_2": alpha_2 + 0.0,
        "beta_1": beta_1 + 0.0,
        "beta_2": beta_2 + 0.0,
        "lam1": lam1,
        "lam2": lam2,
        "lam3": lam3,
        "lam4": lam4,
        "mu1": mu1,
        "mu2": mu2,
        "mu3": mu3,
        "mu4": mu4,
        "weight_h": mass * g_h,
        "load_factor": symmetric_load_factor(mass, a, b, h, kz) if gravity else None,
    }


def symmetric_load_factor(
    mass: float, a: float, b: float, h: float, kz: float
) -> float:
    """Multiple of the weight at which the symmetric platform tips over.

    The smallest ``lambda > 0`` making ``K + lambda K_g`` singular: the
    (Y, phi_x) pair's determinant ``4 k_y (4 b^2 k_z - lambda W h)`` (and the
    (X, phi_y) one's with ``a``) vanishes at ``lambda = 4 k_z b^2 / (W h)``,
    whatever ``k_x, k_y``, so ``4 k_z min(a, b)^2 / (W h)``; ``inf`` for
    ``h <= 0`` (the supports at or above the CM: the weight does not
    overturn), 0 for ``k_z = 0`` under a CM above the supports.
    """
    if h <= 0.0:
        return math.inf
    w_h = mass * STANDARD_GRAVITY * h
    return 4.0 * kz * min(a * a, b * b) / w_h


def symmetric_modal(
    mass: float,
    jx: float,
    jy: float,
    jz: float,
    a: float,
    b: float,
    h: float,
    kx: float,
    ky: float,
    kz: float,
    *,
    gravity: bool = False,
) -> dict[str, float | None]:
    """Eigenpulsations and eigenvector ratios of the symmetric platform.

    Implements section 2.2 and Table 1 of [1]_, with eqs. (21), (22), (24),
    (32) and (33) corrected (``docs/paper-errata.md``); with ``gravity`` the
    same formulas with the load stiffness ``-W h`` in both rocking terms
    (see the module doc).

    Parameters
    ----------
    mass : float
        Body mass ``m`` [kg].
    jx, jy, jz : float
        Principal moments of inertia about the CM ``J_x, J_y, J_z`` [kg m^2].
    a, b : float
        Half-spacing of the supports along x and y [m].
    h : float
        Depth of the support plane below the CM (supports at ``z = -h``) [m].
    kx, ky, kz : float
        Stiffness of each of the four supports along x, y, z [N/m].
    gravity : bool
        Include the load stiffness of the weight (``W = m g``, standard
        gravity): ``p_phi_x^2 = (4 (b^2 k_z + h^2 k_y) - W h) / J_x``,
        ``p_phi_y^2 = (4 (h^2 k_x + a^2 k_z) - W h) / J_y`` and the pairs'
        products ``4 k_y (4 b^2 k_z - W h) / (m J_x)``,
        ``4 k_x (4 a^2 k_z - W h) / (m J_y)``. False (the default) is the
        paper's idealisation.

    Returns
    -------
    dict of str to float or None
        Keys :data:`MODAL_KEYS`, then :data:`GRAVITY_KEYS`:

        - ``p_X, p_Y, p_Z, p_phi_x, p_phi_y, p_phi_z``: uncoupled pulsations
          [rad/s];
        - ``alpha_1 = -4 h k_x / m``, ``beta_1 = -4 h k_y / m``
          [m/(s^2 rad)] and ``alpha_2 = -4 h k_x / J_y``,
          ``beta_2 = -4 h k_y / J_x`` [rad/(m s^2)]: the paper's coupling
          terms, with the paper's signs;
        - ``p1 <= p2`` of ``(X, phi_y)``, ``p3 <= p4`` of ``(Y, phi_x)``,
          ``p5 = p_Z``, ``p6 = p_phi_z`` [rad/s];
        - ``mu1, mu2`` = ``phi_y / X`` of the modes ``p1, p2`` and
          ``mu3, mu4`` = ``phi_x / Y`` of ``p3, p4`` [rad/m]. ``None`` where
          the ratio is undefined: with no coupling (``h == 0`` or a zero
          horizontal stiffness) the pure-rotation mode has ``X = 0``
          (``Y = 0``), and if its pulsation equals the translational one
          the eigenvectors are not unique and both ratios are ``None``; the
          pure-translation mode then has ratio ``0.0``;
        - ``weight_h`` = ``W h`` [N m/rad] (0.0 without gravity),
          ``load_factor`` (:func:`symmetric_load_factor`; None without
          gravity), ``p1_sq ... p6_sq`` the signed squares of ``p1 ... p6``
          [rad^2/s^2]. Where a square is negative (the weight overturns that
          motion: unstable) the pulsation is 0 and the square says by how
          much (``sqrt(-p_sq)`` is the rate of divergence [1/s]); the
          uncoupled ``p_phi_x``, ``p_phi_y`` are 0 likewise.

    Raises
    ------
    ValueError
        If the mass or a moment of inertia is not positive, a stiffness is
        negative, or any parameter is not finite.

    Notes
    -----
    The smaller root of each pair is computed as (product of roots) /
    (larger root) with the product in the cancellation-free form of eqs.
    (15) and (26), ``16 a^2 k_x k_z / (m J_y)``, and each ratio ``mu`` from
    whichever of ``(p^2 - d11)/d12`` and ``d21/(p^2 - d22)`` avoids
    cancellation, so all results keep full relative precision; a zero
    ``k_z`` or ``k_x`` gives a zero pulsation (free mode) without any
    division by zero.

    References
    ----------
    .. [1] The support-vibrations paper, section 2.2, eqs. (12)-(37) and
       Table 1.

    Examples
    --------
    >>> r = symmetric_modal(1e3, 500.0, 500.0, 1e3, 1.0, 1.0, 0.0, 1e5, 1e5, 1e5)
    >>> round(r["p_Z"], 6), r["mu1"], r["mu2"]
    (20.0, 0.0, None)
    """
    return _modal_values(_squares(mass, jx, jy, jz, a, b, h, kx, ky, kz, gravity))


def _modal_values(s: dict[str, float | None]) -> dict[str, float | None]:
    """:func:`symmetric_modal`'s result from the squares of :func:`_squares`."""

    def square(key: str) -> float:
        value = s[key]
        assert value is not None
        return value

    def root(key: str) -> float:
        # an unstable motion (negative square, gravity only) has no pulsation
        return math.sqrt(max(square(key), 0.0))

    return {
        "p_X": root("p_X2"),  # Table 1: 2 sqrt(k_x / m)
        "p_Y": root("p_Y2"),  # Table 1: 2 sqrt(k_y / m)
        "p_Z": root("p_Z2"),  # Eq. (35)
        "p_phi_x": root("p_phi_x2"),  # Table 1: 2 sqrt((b^2 k_z + h^2 k_y)/J_x)
        "p_phi_y": root("p_phi_y2"),  # Table 1: 2 sqrt((h^2 k_x + a^2 k_z)/J_y)
        "p_phi_z": root("p_phi_z2"),  # Eq. (37)
        "alpha_1": s["alpha_1"],  # Table 1
        "alpha_2": s["alpha_2"],  # Table 1
        "beta_1": s["beta_1"],  # Table 1
        "beta_2": s["beta_2"],  # Table 1
        "p1": root("lam1"),  # Eq. (19), as p1^2 = P / p2^2 with P of eq. (15)
        "p2": root("lam2"),  # Eq. (20)
        "p3": root("lam3"),  # Eq. (30), as p3^2 = P / p4^2 with P of eq. (26)
        "p4": root("lam4"),  # Eq. (31)
        "p5": root("p_Z2"),  # Eq. (35)
        "p6": root("p_phi_z2"),  # Eq. (37)
        "mu1": s["mu1"],  # Eq. (21), corrected: see docs/paper-errata.md
        "mu2": s["mu2"],  # Eq. (22), corrected: see docs/paper-errata.md
        "mu3": s["mu3"],  # Eq. (32), corrected: see docs/paper-errata.md
        "mu4": s["mu4"],  # Eq. (33), corrected: see docs/paper-errata.md
        "weight_h": s["weight_h"],
        "load_factor": s["load_factor"],
        "p1_sq": square("lam1"),
        "p2_sq": square("lam2"),
        "p3_sq": square("lam3"),
        "p4_sq": square("lam4"),
        "p5_sq": square("p_Z2"),
        "p6_sq": square("p_phi_z2"),
    }


def symmetric_forced(
    load: str,
    omega: np.ndarray,
    mass: float,
    jx: float,
    jy: float,
    jz: float,
    a: float,
    b: float,
    h: float,
    kx: float,
    ky: float,
    kz: float,
    amplitude: float = 1.0,
    *,
    gravity: bool = False,
) -> dict[str, np.ndarray]:
    """Undamped steady-state amplitudes under a harmonic load at the CM.

    The load is ``amplitude * sin(omega t)`` along or about one body axis;
    every DOF then moves as ``A * sin(omega t)`` and this returns the signed
    ``A`` (negative: in phase opposition with the load). ``Mx`` is section 3a
    of [1]_, eqs. (46)-(48); the other five cases are derived the same way in
    ``docs/closed-forms.md``.

    Parameters
    ----------
    load : {"Mx", "My", "Mz", "Fx", "Fy", "Fz"}
        Moment about (``M*``) or force along (``F*``) a body axis through
        the CM.
    omega : array_like
        Pulsation of the load [rad/s].
    mass, jx, jy, jz, a, b, h, kx, ky, kz : float
        The platform, as in :func:`symmetric_modal` [kg, kg m^2, m, N/m].
    amplitude : float
        Load amplitude ``M_0`` [N m] or ``F_0`` [N].
    gravity : bool
        Include the load stiffness ``-W h`` of the weight in the rocking
        terms (as :func:`symmetric_modal`); False is the paper.

    Returns
    -------
    dict of str to ndarray
        Keys ``X, Y, Z`` [m] and ``phi_x, phi_y, phi_z`` [rad], each shaped
        like ``omega``; zeros for the DOF the load does not excite. At an
        exact resonance the excited amplitudes are infinite (``+-inf``, or
        ``nan`` where the numerator vanishes too).

    Raises
    ------
    ValueError
        For an unknown ``load`` or parameters outside the domain of
        :func:`symmetric_modal`.

    Notes
    -----
    With ``D_1 = (p_1^2 - w^2)(p_2^2 - w^2)``, ``D_2 = (p_3^2 - w^2)(p_4^2 -
    w^2)``, ``J = m i^2``:

    - ``Mx``: ``A_Y = beta_2 M_0 / (m D_2)``,
      ``A_phi_x = (p_Y^2 - w^2) M_0 / (J_x D_2)``, eq. (48);
    - ``My``: ``A_X = -alpha_2 M_0 / (m D_1)``,
      ``A_phi_y = (p_X^2 - w^2) M_0 / (J_y D_1)``;
    - ``Fx``: ``A_X = (p_phi_y^2 - w^2) F_0 / (m D_1)``,
      ``A_phi_y = -alpha_2 F_0 / (m D_1)``;
    - ``Fy``: ``A_Y = (p_phi_x^2 - w^2) F_0 / (m D_2)``,
      ``A_phi_x = beta_2 F_0 / (m D_2)``;
    - ``Fz``: ``A_Z = F_0 / (m (p_Z^2 - w^2))``;
    - ``Mz``: ``A_phi_z = M_0 / (J_z (p_phi_z^2 - w^2))``.

    Where the pair is uncoupled (``alpha_1 alpha_2 = 0`` or ``beta_1 beta_2
    = 0``) the common factor of numerator and denominator is cancelled, so
    the response stays finite at the pulsation of the other DOF.

    References
    ----------
    .. [1] The support-vibrations paper, section 3, eqs. (42)-(50).
    """
    if load not in LOADS:
        raise ValueError(f"load must be one of {', '.join(LOADS)}, got {load!r}")
    s = _squares(mass, jx, jy, jz, a, b, h, kx, ky, kz, gravity)
    sq = {k: float(v) for k, v in s.items() if v is not None}
    w2 = np.asarray(omega, dtype=float) ** 2
    out = {name: np.zeros_like(w2) for name in DOF_NAMES}
    amp = float(amplitude)
    with np.errstate(divide="ignore", invalid="ignore"):
        if load in ("Mx", "Fy"):
            out.update(_forced_y_phi_x(load, sq, w2, amp, mass, jx))
        elif load in ("My", "Fx"):
            out.update(_forced_x_phi_y(load, sq, w2, amp, mass, jy))
        elif load == "Fz":
            # Eq. (10) with F_0 sin(w t) on the right, docs/closed-forms.md
            out["Z"] = amp / (mass * (sq["p_Z2"] - w2))
        else:
            # Mz: eq. (11) with M_0 sin(w t) on the right, docs/closed-forms.md
            out["phi_z"] = amp / (jz * (sq["p_phi_z2"] - w2))
    return out


def _forced_y_phi_x(
    load: str, sq: dict[str, float], w2: np.ndarray, amp: float, mass: float, jx: float
) -> dict[str, np.ndarray]:
    """Y and phi_x under ``Mx`` or ``Fy`` (see :func:`symmetric_forced`)."""
    if sq["beta_1"] == 0.0:
        # Uncoupled Y and phi_x: eqs. (10)-(11) analogues, see
        # docs/closed-forms.md.
        if load == "Mx":
            return {"phi_x": amp / (jx * (sq["p_phi_x2"] - w2))}
        return {"Y": amp / (mass * (sq["p_Y2"] - w2))}
    # (p_3^2 - w^2)(p_4^2 - w^2), denominator of eq. (48)
    d2 = (sq["lam3"] - w2) * (sq["lam4"] - w2)
    if load == "Mx":
        # Eq. (48) of the support-vibrations paper (m i_x^2 = J_x)
        return {
            "Y": sq["beta_2"] * amp / (mass * d2),
            "phi_x": (sq["p_Y2"] - w2) * amp / (jx * d2),
        }
    # Fy: derived like eq. (48), docs/closed-forms.md
    return {
        "Y": (sq["p_phi_x2"] - w2) * amp / (mass * d2),
        "phi_x": sq["beta_2"] * amp / (mass * d2),
    }


def _forced_x_phi_y(
    load: str, sq: dict[str, float], w2: np.ndarray, amp: float, mass: float, jy: float
) -> dict[str, np.ndarray]:
    """X and phi_y under ``My`` or ``Fx`` (see :func:`symmetric_forced`)."""
    if sq["alpha_1"] == 0.0:
        # Uncoupled X and phi_y, docs/closed-forms.md
        if load == "My":
            return {"phi_y": amp / (jy * (sq["p_phi_y2"] - w2))}
        return {"X": amp / (mass * (sq["p_X2"] - w2))}
    # (p_1^2 - w^2)(p_2^2 - w^2), docs/closed-forms.md
    d1 = (sq["lam1"] - w2) * (sq["lam2"] - w2)
    if load == "My":
        # Eqs. (49)-(50) case, derived in docs/closed-forms.md
        return {
            "X": -sq["alpha_2"] * amp / (mass * d1),
            "phi_y": (sq["p_X2"] - w2) * amp / (jy * d1),
        }
    # Fx, derived in docs/closed-forms.md
    return {
        "X": (sq["p_phi_y2"] - w2) * amp / (mass * d1),
        "phi_y": -sq["alpha_2"] * amp / (mass * d1),
    }


def symmetric_stiffness(
    a: float, b: float, h: float, kx: float, ky: float, kz: float
) -> np.ndarray:
    """Stiffness matrix of the paper's four supports, eq. (3) corrected.

    Parameters
    ----------
    a, b, h : float
        Supports at ``(+-a, +-b, -h)`` [m].
    kx, ky, kz : float
        Stiffness of each support along x, y, z [N/m].

    Returns
    -------
    ndarray, shape (6, 6)
        [N/m, N/rad, N m/rad], DOF order ``X, Y, Z, phi_x, phi_y, phi_z``.
        ``K[Y, phi_x] = +4 h k_y`` as in the matrix form of eq. (3), not the
        ``-4 h k_y`` of its tabular form (``docs/paper-errata.md``).
    """
    k = np.zeros((6, 6))
    k[0, 0] = 4.0 * kx  # Eq. (3)
    k[1, 1] = 4.0 * ky  # Eq. (3)
    k[2, 2] = 4.0 * kz  # Eq. (3)
    k[3, 3] = 4.0 * (b * b * kz + h * h * ky)  # Eq. (3)
    k[4, 4] = 4.0 * (h * h * kx + a * a * kz)  # Eq. (3)
    k[5, 5] = 4.0 * (a * a * ky + b * b * kx)  # Eq. (3)
    k[0, 4] = k[4, 0] = -4.0 * h * kx + 0.0  # Eq. (3)
    # Eq. (3) matrix form; its tabular form has the wrong sign
    k[1, 3] = k[3, 1] = 4.0 * h * ky + 0.0
    return k


def symmetric_load_stiffness(mass: float, h: float) -> np.ndarray:
    """Load stiffness of the weight on the paper's four supports, 6x6.

    Each support carries ``W/4`` (``W = m g``) at ``(+-a, +-b, -h)``: the
    general ``K_g`` of :func:`eli_vib.physics.gravity.geometric_stiffness`
    reduces to ``-W h`` on ``phi_x`` and ``phi_y`` (``a`` and ``b`` cancel in
    the sums) and 0 elsewhere [N m/rad].
    """
    k = np.zeros((6, 6))
    k[3, 3] = k[4, 4] = -mass * STANDARD_GRAVITY * h + 0.0
    return k


def from_system(system: System) -> dict[str, float | None] | None:
    """Closed-form modal quantities of a platform built on the paper's layout.

    Parameters
    ----------
    system : System
        Solver-ready platform.

    Returns
    -------
    dict or None
        :func:`symmetric_modal` of the system, with the load stiffness of
        the weight when ``system.gravity_stiffness`` (``gravity=True``: the
        numeric modes include it then), or ``None`` when the closed
        forms do not apply: ``system.symmetric`` is not set, a support is an
        air spring or has a frequency-dependent stiffness, the inertia
        tensor is not diagonal, or the assembled stiffness matrix (which
        also sees rotated support axes, rotational stiffness and any extra
        support) differs from eq. (3) of the layout, all to
        :data:`MATCH_RTOL`.
    """
    layout = system.symmetric
    if layout is None or system.air is not None or system.dynamic:
        return None
    j = np.asarray(system.inertia, dtype=float)
    jd = np.diag(j)
    if np.any(jd <= 0.0) or np.any(
        np.abs(j - np.diag(jd)) > MATCH_RTOL * np.sqrt(np.outer(jd, jd))
    ):
        return None
    kx, ky, kz = (float(v) for v in np.asarray(layout.k, dtype=float))
    expected = symmetric_stiffness(layout.a, layout.b, layout.h, kx, ky, kz)
    _, assembled, _ = matrices(system)
    d = np.abs(np.diag(expected))
    # Scale each entry by its row and column stiffness (units differ between
    # translations and rotations); a DOF with no stiffness must get none.
    scale = np.sqrt(np.outer(d, d))
    if np.any(np.abs(assembled - expected) > MATCH_RTOL * scale):
        return None
    return symmetric_modal(
        float(system.mass),
        float(jd[0]),
        float(jd[1]),
        float(jd[2]),
        float(layout.a),
        float(layout.b),
        float(layout.h),
        kx,
        ky,
        kz,
        gravity=system.gravity_stiffness,
    )
