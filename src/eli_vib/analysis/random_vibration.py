"""Random vibration of a design: the library call behind ``eli-vib random``.

Each input is a one-sided PSD: a floor acceleration along X, Y or Z
[(m/s^2)^2/Hz] or a force along x, y or z at a body point [N^2/Hz]; inputs
are uncorrelated. The transfer function of every output (relative
displacement and absolute acceleration of the six DOF and of each named
point, stroke and force of each support) to each input comes from the
shared harmonic response model (:mod:`eli_vib.physics.frf`, as
:mod:`eli_vib.analysis.sweep` uses it) on a grid that resolves every
resonance (:func:`eli_vib.physics.random_vibration.integration_grid`), and
``S_y = sum_i |H_yi|^2 S_i``. See docs/random.md.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from eli_vib import AXES, DOF_NAMES
from eli_vib.analysis import elastomer
from eli_vib.analysis.modal import ModalResult, analyse
from eli_vib.design import Design, System
from eli_vib.physics import random_vibration as rv
from eli_vib.physics.criteria import third_octave_bands
from eli_vib.physics.frf import ResponseModel
from eli_vib.physics.random_vibration import PsdInput
from eli_vib.physics.rigid_body import (
    force_at_point,
    point_transform,
    support_stroke_rows,
)

DEFAULT_DURATION_S = 3600.0
"""Duration of the peak factor when none is given [s] (one hour)."""

Path = tuple[str, ...]


@dataclass(frozen=True)
class RandomResult:
    """Response PSDs, RMS and peaks of every output."""

    frequency_hz: np.ndarray
    """Integration grid (n_f,) [Hz]."""
    paths: tuple[Path, ...]
    """Each series' key in the JSON trees (as ``simulate``'s ``peaks``)."""
    psd: np.ndarray
    """Response PSD of each series (n_series, n_f) [unit²/Hz]."""
    rms: np.ndarray
    """RMS of each series (n_series,) [SI]."""
    zero_crossing_hz: np.ndarray
    """Zero up-crossing rate ``sqrt(m2/m0)`` of each series [Hz]."""
    peak_factor: np.ndarray
    """Davenport's factor for ``duration_s`` of each series [-]."""
    duration_s: float
    inputs: tuple[PsdInput, ...]
    input_psd: np.ndarray
    """Each input's PSD on the grid (n_inputs, n_f) [SI]."""
    input_rms: np.ndarray
    """Each input's RMS [m/s², N]."""
    band_centre_hz: np.ndarray
    band_nominal_hz: np.ndarray
    band_velocity: dict[str, np.ndarray]
    """Per point: one-third-octave RMS absolute velocity (3, n_bands) [m/s]."""
    natural_hz: np.ndarray
    warnings: list[str] = field(default_factory=list)

    @property
    def peak(self) -> np.ndarray:
        """Expected largest value in ``duration_s``: factor x RMS [SI]."""
        return np.asarray(self.peak_factor * self.rms)


def _resonances(result: ModalResult, model: object) -> tuple[np.ndarray, np.ndarray]:
    """Natural frequencies and half-power half-widths [Hz] to resolve."""
    if isinstance(model, ResponseModel):
        w = model.omega_n
        safe = np.where(w > 0, w, 1.0)
        zeta = np.diag(model.damping) / (2 * safe) + model.kstar.imag / safe**2 / 2
        fn = np.where(model.rigid, 0.0, w / (2 * np.pi))
        # modes coupled by damping: their complex poles (and for a group too
        # near-defective for poles, the undamped modes' values)
        j = np.concatenate([model.single, *(g.index for g in model.solved)])
        j = j.astype(np.intp)
        poles = model.poles[model.poles.imag > 0]
        return (
            np.concatenate([fn[j], np.abs(poles) / (2 * np.pi)]),
            np.concatenate([zeta[j] * fn[j], -poles.real / (2 * np.pi)]),
        )
    # stiffness tables: the tables' loss at each mode's own frequency (the
    # dampers add width; narrower nodes still resolve a wider peak)
    _, info = elastomer.mode_info(result)
    fn = np.asarray(info.frequency_hz, dtype=float)
    gamma = np.maximum(0.5 * np.asarray(info.loss) * fn, 1e-3 * fn)
    return fn, gamma


def _undamped(result: ModalResult, model: object) -> list[str]:
    """The elastic modes no damping acts on (their response is unbounded)."""
    if not isinstance(model, ResponseModel):
        return []
    bad = [
        j
        for j in range(6)
        if not model.rigid[j]
        and not np.any(model.damping[j])
        and model.kstar[j].imag == 0
    ]
    return [f"{j + 1} ({result.modes.labels[j]})" for j in bad]


def _paths(design: Design) -> list[Path]:
    s = design.system
    out: list[Path] = [("relative_displacement", n) for n in DOF_NAMES]
    out += [("absolute_acceleration", n) for n in DOF_NAMES]
    for name in s.points:
        out += [("points", name, "relative_displacement", a) for a in AXES]
        out += [("points", name, "absolute_acceleration", a) for a in AXES]
    for name in s.support_names:
        out += [("supports", name, "deformation", a) for a in AXES]
        out += [("supports", name, "force", a) for a in AXES]
    return out


def _transfer(
    design: Design, model: object, one: PsdInput, f_hz: np.ndarray, eta: float
) -> tuple[np.ndarray, np.ndarray]:
    """Transfer of every series (n_series, n_f) and of point velocities.

    Per unit input: a floor acceleration of 1 m/s^2 (floor displacement
    ``-1 / omega^2``) or a force of 1 N.
    """
    s = design.system
    omega = 2 * np.pi * f_hz
    n = f_hz.size
    if one.kind == "base":
        # linear in the floor motion: the response to a unit floor
        # displacement (the same at every frequency: the model's fast path),
        # times the floor displacement -1 / omega^2 of a unit acceleration
        unit = np.zeros(6)
        unit[one.index] = 1.0
        scale = (-1.0 / omega**2)[:, None]
        q = model.response(omega, None, unit) * scale  # type: ignore[attr-defined]
        rel = q.copy()
        rel[:, one.index] -= scale[:, 0]
    else:
        vec = np.zeros(3)
        vec[one.index] = 1.0
        load = force_at_point(np.zeros(3) if one.r is None else one.r, vec)
        q = model.response(omega, load, None)  # type: ignore[attr-defined]
        rel = q
    acc = -(omega**2)[:, None] * q
    rows = [rel.T, acc.T]
    g = [point_transform(np.asarray(r, dtype=float)) for r in s.points.values()]
    vel: list[np.ndarray] = []
    if g:
        gall = np.concatenate(g)  # (3 P, 6)
        prel = gall @ rel.T
        pacc = gall @ acc.T
        vel = [(gall @ q.T) * (1j * omega)]
        for i in range(len(g)):
            rows += [prel[3 * i : 3 * i + 3], pacc[3 * i : 3 * i + 3]]
    rows += _support_rows(s, rel, f_hz, eta)
    v = vel[0] if vel else np.zeros((0, n), dtype=complex)
    return np.concatenate(rows), v


def _support_rows(
    s: System, rel: np.ndarray, f_hz: np.ndarray, eta: float
) -> list[np.ndarray]:
    """Stroke and force of each support along its own axes, (3, n_f) each."""
    n = f_hz.size
    live, values = support_stroke_rows(rel, s.positions, s.rotations)
    stroke = np.zeros((3 * len(s.support_names), n), dtype=complex)
    stroke[live] = values
    omega = 2 * np.pi * f_hz
    # k (1 + i eta) + i omega c per support axis (rigid_body.support_force)
    dyn = (s.k.reshape(-1, 1) * (1 + 1j * eta)) + 1j * omega * s.c.reshape(-1, 1)
    if s.dynamic:
        # deferred: only stiffness tables need them (start-up time)
        from eli_vib.physics.elastomer import support_stiffness, table_axes

        for row in table_axes(s):
            i, a = divmod(row, 3)
            kc = support_stiffness(s, i, f_hz, eta)[:, a]
            dyn[row] = kc + 1j * omega * s.c[i, a]
    force = stroke * dyn
    out = []
    for i in range(len(s.support_names)):
        out += [stroke[3 * i : 3 * i + 3], force[3 * i : 3 * i + 3]]
    return out


def random_response(
    design: Design,
    inputs: Sequence[PsdInput],
    duration_s: float | None = None,
    modal_result: ModalResult | None = None,
) -> RandomResult:
    """Response of a design to uncorrelated PSD inputs.

    Parameters
    ----------
    design : Design
    inputs : sequence of PsdInput
        At least one.
    duration_s : float, optional
        Duration of the peak factor [s] (default :data:`DEFAULT_DURATION_S`).
    modal_result : ModalResult, optional
        The design's modal analysis, if done.

    Raises
    ------
    ValueError
        No input, or an elastic mode without damping (unbounded response).
    """
    if not inputs:
        raise ValueError("no PSD input")
    result = modal_result or analyse(design.system, design.damping)
    if design.system.dynamic:
        result = elastomer.ensure(result)
        model: object = elastomer.response_model(result)
    else:
        model = result.response_model
    undamped = _undamped(result, model)
    if undamped:
        raise ValueError(
            f"no damping acts on mode{'s' if len(undamped) > 1 else ''} "
            f"{', '.join(undamped)}: the random response is unbounded; give damping"
        )
    duration = DEFAULT_DURATION_S if duration_s is None else float(duration_s)
    f_lo = min(float(i.frequency_hz[0]) for i in inputs)
    f_hi = max(float(i.frequency_hz[-1]) for i in inputs)
    bands = third_octave_bands(f_lo, f_hi)
    keep = (bands.upper_hz > f_lo) & (bands.lower_hz < f_hi)
    lower = np.clip(bands.lower_hz[keep], f_lo, f_hi)
    upper = np.clip(bands.upper_hz[keep], f_lo, f_hi)
    fn, gamma = _resonances(result, model)
    f = rv.integration_grid(
        f_lo,
        f_hi,
        fn,
        gamma,
        np.concatenate([*(i.frequency_hz for i in inputs), lower, upper]),
    )
    eta = float(design.damping.eta or 0.0)
    paths = _paths(design)
    psd = np.zeros((len(paths), f.size))
    n_points = len(design.system.points)
    vel_psd = np.zeros((3 * n_points, f.size))
    s_in = np.stack([i.at(f) for i in inputs])
    for one, s_i in zip(inputs, s_in, strict=True):
        h, v = _transfer(design, model, one, f, eta)
        psd += (h.real**2 + h.imag**2) * s_i
        vel_psd += (v.real**2 + v.imag**2) * s_i
    m0, m2 = rv.moments(f, psd)
    nu0 = rv.zero_crossing_hz(m0, m2)
    band_v = rv.band_rms(f, vel_psd, lower, upper) if n_points else np.zeros((0, 0))
    warnings = list(design.warnings)
    if design.system.dynamic:
        warnings += elastomer.table_notes(result, f, "the random response")
    return RandomResult(
        frequency_hz=f,
        paths=tuple(paths),
        psd=psd,
        rms=np.sqrt(m0),
        zero_crossing_hz=nu0,
        peak_factor=rv.peak_factor(nu0, duration),
        duration_s=duration,
        inputs=tuple(inputs),
        input_psd=s_in,
        input_rms=np.sqrt(rv.trapezoid(s_in, f)),
        band_centre_hz=bands.centres_hz[keep],
        band_nominal_hz=bands.nominal_hz[keep],
        band_velocity={
            name: band_v[3 * i : 3 * i + 3]
            for i, name in enumerate(design.system.points)
        },
        natural_hz=np.asarray(result.modes.frequency_hz, dtype=float),
        warnings=warnings,
    )
