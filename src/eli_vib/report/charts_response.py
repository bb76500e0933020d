"""Charts of the responses: ``sweep``, ``simulate`` and ``study`` pictures.

Each chart is a ``<x>_figure`` function that builds a matplotlib Figure
from the result objects (through :func:`eli_vib.report.figures.new_figure`,
so this module imports no matplotlib) and returns it; the Run's ``plot``
saves it, the HTML report inlines it. The plotted data can be read back from
the figure: every curve is a ``Line2D`` with gid ``"curve"`` and the curve's
name as its label; natural frequencies have gid ``"natural"``, operating
frequencies ``"operating"``, peak markers ``"peak"`` and limit lines
``"limit"``.

Units (the transfer of a unit input carries the input's unit):
:func:`eli_vib.report.sweep.transfer_unit` gives ``m/N``, ``rad/(N·m)``,
``rad/m`` ...
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import AXES, DOF_NAMES
from eli_vib.errors import UsageError
from eli_vib.physics.rigid_body import ground_displacement
from eli_vib.report.common import fmt
from eli_vib.report.drives import input_unit, ratio_unit, transfer_unit
from eli_vib.report.figures import new_figure, stamp

if TYPE_CHECKING:  # the results are only read here
    from eli_vib.analysis.simulate import SimulationResult
    from eli_vib.analysis.sweep import SweepResult

__all__ = [
    "input_unit",
    "operating_frequencies",
    "ratio_unit",
    "simulate_figure",
    "simulate_panels",
    "study_figure",
    "sweep_figure",
    "sweep_panels",
    "transfer_unit",
]

SWEEP_WHAT = ("dof", "points", "supports")
"""What ``SweepRun.plot`` can draw."""
SIMULATE_WHAT = ("dof", "supports")
"""What ``SimulateRun.plot`` can draw."""
MAX_CURVES = 12
"""Curves drawn on one panel of supports (the largest; the legend says so)."""
MAX_POINTS = 8
"""Named points drawn by ``what="points"`` (one axes each; the first ones)."""
MAX_SAMPLES = 20_000
"""Above this many samples a history is drawn as its min/max envelope."""


# --- units -----------------------------------------------------------------


def _axis_label(word: str, response: str, per: str | None) -> str:
    """``receptance [m/N]``, ``transmissibility [-]``, ``rotation [rad]``."""
    if per is None:
        return f"{word} [{response}]"
    if per == response and word in ("displacement", "rotation"):
        return "transmissibility [-]"
    if word == "displacement" and per == "N":
        return "receptance [m/N]"
    return f"{word} [{ratio_unit(response, per)}]"


def study_unit(target: str, component: int = 0) -> str:
    """The unit of a study parameter's value (``k``: N/m, ``orientation``: deg)."""
    if target == "air":
        return "m²" if component == 1 else "m³"
    return {
        "mass": "kg",
        "radius": "m",
        "inertia": "kg·m²",
        "a": "m",
        "b": "m",
        "h": "m",
        "k": "N/m",
        "kr": "N·m/rad",
        "position": "m",
        "orientation": "deg",
    }.get(target, "-")


def operating_frequencies(limits: Any) -> dict[str, float]:
    """Named operating frequencies of a :class:`~eli_vib.checks.Limits` [Hz].

    The avoid bands (``compressor``) and the human-comfort excitations
    (``comfort at desk``); for :func:`sweep_figure`'s ``operating_hz``.
    """
    out: dict[str, float] = {}
    if limits is None:
        return out
    for a in limits.avoid:
        out[a.name] = float(a.frequency_hz)
    for h in limits.human:
        out[f"{h.purpose} at {h.point}"] = float(h.frequency_hz)
    return out


# --- shared drawing --------------------------------------------------------


def _loglog(ax: Any, f: np.ndarray, name: str, z: np.ndarray) -> bool:
    """Draw ``|z|`` against f on log axes (zeros, infinities, 0 Hz left out)."""
    amp = np.abs(z)
    ok = np.isfinite(amp) & (amp > 0) & (f > 0)
    if not ok.any():
        return False
    n = sum(line.get_gid() == "curve" for line in ax.lines)
    style = ("-", "--", ":")[min(n // 10, 2)]  # ten colours, then dashes
    ax.plot(f[ok], amp[ok], label=name, gid="curve", linewidth=1.1, linestyle=style)
    return True


def _phase(ax: Any, f: np.ndarray, name: str, z: np.ndarray) -> None:
    """The phase [deg], unwrapped along the grid (finite values only)."""
    ok = np.isfinite(z) & (np.abs(z) > 0) & (f > 0)
    if ok.sum() < 1:
        return
    ph = np.degrees(np.unwrap(np.angle(z[ok])))
    ax.plot(f[ok], ph, label=name, gid="curve", linewidth=1.0)


def _mark_frequencies(
    axes: Sequence[Any],
    natural_hz: np.ndarray,
    labels: Sequence[str],
    operating_hz: Mapping[str, float],
    f: np.ndarray,
    scale: float = 1.0,
) -> None:
    """Natural and operating frequencies as vertical lines on every axes.

    ``f1`` ... (and the operating frequencies' names, in red) on a top axis;
    each line's frequency and mode label in the first axes' legend. ``f``
    is the x axis: frequencies times ``scale`` (60 for a run-up in rpm).
    """
    if scale != 1.0:
        natural_hz = np.asarray(natural_hz, dtype=float) * scale
        operating_hz = {k: v * scale for k, v in operating_hz.items()}
    unit = "Hz" if scale == 1.0 else "rpm"
    pos = f[f > 0]
    if pos.size < 2:
        return
    lo, hi = float(pos.min()), float(pos.max())
    marks = [
        (
            float(fn),
            f"f{j + 1}",
            f"f{j + 1} {fn:.4g} {unit}" + (f" {labels[j]}" if j < len(labels) else ""),
            True,
        )
        for j, fn in enumerate(np.asarray(natural_hz, dtype=float).ravel())
        if np.isfinite(fn) and fn > 0
    ]
    marks += [
        (float(v), k, f"{k} {v:.4g} {unit}", False) for k, v in operating_hz.items()
    ]
    marks = [m for m in marks if lo <= m[0] <= hi]
    for fn, _, text, natural in marks:
        for i, ax in enumerate(axes):
            ax.axvline(
                fn,
                color="0.45" if natural else "tab:red",
                linestyle="--" if natural else ":",
                linewidth=0.8 if natural else 1.4,
                gid="natural" if natural else "operating",
                label=text if i == 0 else None,
            )
    for ax in axes:
        ax.set_xlim(lo, hi)
    if marks and axes:
        top = axes[0].secondary_xaxis("top")
        top.set_xticks([m[0] for m in marks], labels=[m[1] for m in marks])
        top.tick_params(labelsize="x-small", labelrotation=90, length=3)
        top.set_xticks([], minor=True)
        for tick, m in zip(top.get_xticklabels(), marks, strict=True):
            tick.set_color("0.3" if m[3] else "tab:red")


def _phase_ticks(ax: Any) -> None:
    """Phase ticks at multiples of 90 degrees (180 or 360 on a long span)."""
    lo, hi = ax.get_ylim()
    step = 90.0 if hi - lo <= 400 else (180.0 if hi - lo <= 1100 else 360.0)
    ax.set_yticks(np.arange(np.ceil(lo / step) * step, hi + 0.5 * step, step))
    ax.set_ylim(lo, hi)


def _legend(ax: Any, note: str | None = None) -> None:
    """The axes' legend beside it (outside, where it hides no curve)."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(
            handles,
            labels,
            loc="upper left",
            bbox_to_anchor=(1.01, 1.0),
            fontsize="x-small",
            title=note,
            title_fontsize="x-small",
        )


def _largest(curves: list[tuple[str, np.ndarray]]) -> tuple[list, str | None]:
    """The :data:`MAX_CURVES` curves with the largest finite amplitude."""
    if len(curves) <= MAX_CURVES:
        return curves, None
    top = [float(np.nanmax(np.where(np.isfinite(z), np.abs(z), 0))) for _, z in curves]
    keep = sorted(np.argsort(top)[::-1][:MAX_CURVES])
    return [curves[i] for i in keep], f"largest {MAX_CURVES} of {len(curves)}"


# --- sweep -----------------------------------------------------------------


def _floor_scale(result: SweepResult) -> tuple[np.ndarray | None, str | None]:
    """One floor input: its displacement over the grid and unit (m or rad)."""
    if result.transmissibility is None:
        return None, None
    base = next(d for d in result.drives if d.kind == "base")
    g = ground_displacement([base], 2 * np.pi * result.frequency_hz)
    assert g is not None
    return g[:, base.index], "rad" if base.index >= 3 else "m"


def sweep_panels(result: SweepResult, what: str = "dof") -> list[dict[str, Any]]:
    """The panels a sweep picture has: ``{"ylabel", "curves": [(name, z)]}``.

    ``z`` is complex over ``result.frequency_hz``: for one floor input the
    response over the floor's displacement (the transmissibility: ``[-]``
    and ``rad/m``), else the response itself, in ``m/N`` ... for one unit
    load (:func:`transfer_unit`) and ``m``, ``rad`` otherwise. Curves that
    are zero everywhere are left out, and so are empty panels.
    """
    if what not in SWEEP_WHAT:
        raise UsageError(f"what= must be one of {', '.join(SWEEP_WHAT)}, got {what!r}")
    floor, floor_unit = _floor_scale(result)
    drives = result.drives
    load_unit = None
    if floor is None and len(drives) == 1 and abs(drives[0].amplitude) == 1.0:
        load_unit = input_unit(drives[0])
    per = floor_unit or load_unit

    def scaled(z: np.ndarray) -> np.ndarray:
        if floor is None:
            return z
        with np.errstate(divide="ignore", invalid="ignore"):
            return z / (floor[:, None] if z.ndim == 2 else floor)

    panels: list[dict[str, Any]] = []
    if what == "dof":
        q = result.transmissibility if floor is not None else result.response
        assert q is not None
        for word, unit, cols in (
            ("displacement", "m", (0, 1, 2)),
            ("rotation", "rad", (3, 4, 5)),
        ):
            label = _axis_label(word, unit, per)
            panels.append(
                {"ylabel": label, "curves": [(DOF_NAMES[i], q[:, i]) for i in cols]}
            )
    elif what == "points":
        names = list(result.points)
        for name in names[:MAX_POINTS]:
            motion = result.points[name]
            t = result.point_transmissibility
            z = t[name] if floor is not None and name in t else motion["displacement"]
            label = _axis_label("displacement", "m", per)
            curves = [(a, z[:, j]) for j, a in enumerate(AXES)]
            if len(names) > MAX_POINTS and name == names[MAX_POINTS - 1]:
                name += f" (the first {MAX_POINTS} of {len(names)} points)"
            panels.append({"ylabel": label, "curves": curves, "title": name})
    else:
        sup = result.supports
        items = [] if sup is None else list(sup.items())
        for key, word, unit in (
            ("deformation", "stroke", "m"),
            ("force", "force", "N"),
        ):
            curves = [
                (f"{n} {a}", scaled(v[key])[:, j])
                for n, v in items
                for j, a in enumerate(AXES)
            ]
            panels.append({"ylabel": _axis_label(word, unit, per), "curves": curves})
    for p in panels:
        p["curves"] = [(n, z) for n, z in p["curves"] if np.any(np.abs(z) > 0)]
        p["curves"], p["note"] = _largest(p["curves"])
    return [p for p in panels if p["curves"]]


def sweep_figure(
    result: SweepResult,
    title: str,
    source: str | None = None,
    *,
    what: str = "dof",
    phase: bool = False,
    mode_labels: Sequence[str] = (),
    operating_hz: Mapping[str, float] | None = None,
) -> Any:
    """The sweep's picture: amplitude (log-log) per panel, phase on request.

    A run-up (an unbalance's sweep over its speed range) is drawn against
    the shaft speed [rpm], its natural frequencies marked in rpm.

    Parameters
    ----------
    result : SweepResult
    title : str
        What and the platform's name (``"Table: Fz at CM"``).
    source : str, optional
        The platform file (stamped under the title).
    what : {"dof", "points", "supports"}
        The six DOF (translations and rotations on separate axes), each named
        point's displacement per axis, or each support's stroke and force.
    phase : bool
        A phase axis under each amplitude axis.
    mode_labels : sequence of str
        The modes' labels, written beside ``f1`` ... ``f6``.
    operating_hz : mapping of str to float, optional
        Operating frequencies to mark (name -> Hz), e.g.
        :func:`operating_frequencies` of the limits.

    Returns
    -------
    matplotlib.figure.Figure
    """
    panels = sweep_panels(result, what)
    rpm = result.speed_rpm
    scale = 1.0 if rpm is None else 60.0
    f = np.asarray(result.frequency_hz, dtype=float) * scale
    n = max(len(panels), 1)
    rows = n * (2 if phase else 1)
    fig = new_figure(9.5, min(2.2 + (3.6 if phase else 2.8) * n, 22.0))
    ratios = [3, 1.4] * n if phase else [1] * n
    grid = fig.subplots(
        rows, 1, sharex=True, squeeze=False, gridspec_kw={"height_ratios": ratios}
    )[:, 0]
    amp_axes = list(grid[:: 2 if phase else 1])
    for k, ax in enumerate(amp_axes):
        ax.set_xscale("log" if result.log else "linear")
        if k >= len(panels):
            ax.text(0.5, 0.5, "nothing moves", transform=ax.transAxes, ha="center")
            continue
        p = panels[k]
        drawn = [_loglog(ax, f, name, z) for name, z in p["curves"]]
        if any(drawn):
            ax.set_yscale("log")
        ax.set_ylabel(p["ylabel"])
        if p.get("title"):
            ax.set_title(p["title"], fontsize="small", loc="left")
        if phase:
            ph = grid[2 * k + 1]
            for name, z in p["curves"]:
                _phase(ph, f, name, z)
            ph.set_ylabel("phase [deg]")
            _phase_ticks(ph)
    _mark_frequencies(
        list(grid), result.natural_hz, mode_labels, operating_hz or {}, f, scale
    )
    for k, ax in enumerate(amp_axes):
        _legend(ax, panels[k]["note"] if k < len(panels) else None)
    for ax in grid:
        ax.grid(True, which="major", linewidth=0.4)
        ax.grid(True, which="minor", axis="x", linewidth=0.2)
    grid[-1].set_xlabel("frequency [Hz]" if rpm is None else "speed [rpm]")
    if result.log:
        _plain_log_ticks(grid[-1], f)
    stamp(fig, title, source)
    return fig


PLAIN_DECADES = 2.0
"""A log axis spanning fewer decades than this is labelled in plain numbers
(1-2-5: 500, 1000, 2000 rpm; within one decade 1-2-3-4-5-6-8: 300, 400, 500,
600, 800 rpm): its decades alone would leave one label or none, in powers of
ten."""


def _plain_log_ticks(ax: Any, x: np.ndarray) -> None:
    """Plain labels on a log x axis that spans less than two decades."""
    lo, hi = float(np.min(x)), float(np.max(x))
    if not (lo > 0.0 and hi > lo) or np.log10(hi / lo) >= PLAIN_DECADES:
        return
    from matplotlib import ticker  # deferred: drawing only

    subs = (1.0, 2.0, 5.0) if np.log10(hi / lo) >= 1.0 else (1, 2, 3, 4, 5, 6, 8)
    ax.xaxis.set_major_locator(ticker.LogLocator(base=10.0, subs=subs))
    ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax.xaxis.set_minor_formatter(ticker.NullFormatter())


# --- simulate --------------------------------------------------------------


def _envelope(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A long history as the min and max of buckets (its extremes kept)."""
    n = y.size
    if n <= MAX_SAMPLES:
        return t, y
    b = -(-n // (MAX_SAMPLES // 2))
    m = n // b * b
    yb, tb = y[:m].reshape(-1, b), t[:m].reshape(-1, b)
    lo, hi = yb.argmin(axis=1), yb.argmax(axis=1)
    first = np.minimum(lo, hi)[:, None]
    second = np.maximum(lo, hi)[:, None]
    idx = np.concatenate([first, second], axis=1)
    rows = np.arange(len(yb))[:, None]
    return (
        np.append(tb[rows, idx].ravel(), t[m:]),
        np.append(yb[rows, idx].ravel(), y[m:]),
    )


def _history_with_peak(
    ax: Any,
    t: np.ndarray,
    name: str,
    y: np.ndarray,
    peak: float,
    at_s: float,
    unit: str,
    *,
    annotate: bool = False,
) -> None:
    """A history and its peak: a marker at (time, signed value).

    The legend entry is ``NAME: PEAK UNIT @ T s``; ``annotate`` writes it in
    the axes' corner too (the panel's largest).
    """
    tt, yy = _envelope(t, y)
    text = f"{fmt(peak)} {unit} @ {at_s:.4g} s"
    n = sum(line.get_gid() == "curve" for line in ax.lines)
    style = ("-", "--", ":")[min(n // 10, 2)]  # ten colours, then dashes
    (line,) = ax.plot(
        tt, yy, label=f"{name}: {text}", gid="curve", linewidth=0.8, linestyle=style
    )
    k = int(np.argmin(np.abs(t - at_s)))  # the peak's sample
    value = float(y[k]) if abs(abs(float(y[k])) - peak) <= 1e-12 * peak else peak
    ax.plot(
        [at_s],
        [value],
        marker="o",
        markersize=4,
        linestyle="none",
        color=line.get_color(),
        gid="peak",
    )
    if annotate:  # in the corner, inside the axes: it never runs into a neighbour
        ax.text(
            0.99,
            0.97,
            f"largest: {name}: {text}",
            transform=ax.transAxes,
            ha="right",
            va="top",
            fontsize="x-small",
            color=line.get_color(),
            bbox={"facecolor": "white", "edgecolor": "0.8", "alpha": 0.85},
        )


def simulate_panels(
    result: SimulationResult, what: str = "dof"
) -> list[dict[str, Any]]:
    """The response panels: ``{"ylabel", "unit", "curves": [(name, y, peak, t)]}``.

    ``peak`` and ``t`` are the series' peak ``|value|`` and its time, as
    the JSON's ``peaks`` (``value``, ``time_s``). Series that stay 0 are
    left out, and so are empty panels.
    """
    if what not in SIMULATE_WHAT:
        raise UsageError(
            f"what= must be one of {', '.join(SIMULATE_WHAT)}, got {what!r}"
        )
    r = result.response
    if r.displacement.history is None:
        raise UsageError("no histories to draw: simulate with history=True")
    spec: list[tuple[str, str, str, tuple[str, ...]]] = [
        ("relative displacement [m]", "m", "displacement", DOF_NAMES[:3]),
        ("relative rotation [rad]", "rad", "displacement", DOF_NAMES[3:]),
    ]
    if what == "supports":
        spec = [
            ("stroke [m]", "m", "support_stroke", AXES),
            ("support force [N]", "N", "support_force", AXES),
        ]
    panels = []
    for ylabel, unit, quantity, cols in spec:
        curves = []
        for ch in r.channels():
            if ch.quantity != quantity or ch.history is None or ch.peak == 0:
                continue
            if ch.component not in cols:
                continue
            name = ch.component if not ch.item else f"{ch.item} {ch.component}"
            curves.append((name, np.asarray(ch.history), ch.peak, ch.time_s))
        if len(curves) > MAX_CURVES:
            curves = sorted(curves, key=lambda c: -c[2])[:MAX_CURVES]
            note = f"largest {MAX_CURVES}"
        else:
            note = None
        if curves:
            panels.append(
                {"ylabel": ylabel, "unit": unit, "curves": curves, "note": note}
            )
    return panels


def _input_curves(
    ground: Mapping[str | int, np.ndarray] | None, load: np.ndarray | None
) -> tuple[str, list[tuple[str, np.ndarray]]]:
    """The inputs to draw above the response, and their axis label."""
    if ground:
        curves = [
            (f"floor {DOF_NAMES[k] if isinstance(k, int) else k}", np.asarray(a))
            for k, a in ground.items()
        ]
        rot = all(str(n).split()[-1].startswith("phi") for n, _ in curves)
        unit = "rad/s²" if rot else "m/s²"
        return f"floor acceleration [{unit}]", curves
    if load is not None:
        lv = np.asarray(load)
        names = ("Fx [N]", "Fy [N]", "Fz [N]", "Mx [N·m]", "My [N·m]", "Mz [N·m]")
        curves = [(names[j], lv[:, j]) for j in range(6) if np.any(lv[:, j])]
        return "load at the CM [N, N·m]", curves
    return "", []


def simulate_figure(
    result: SimulationResult,
    title: str,
    source: str | None = None,
    *,
    what: str = "dof",
    ground: Mapping[str | int, np.ndarray] | None = None,
    load: np.ndarray | None = None,
) -> Any:
    """The time-history picture: the input above the response, peaks marked.

    Parameters
    ----------
    result : SimulationResult
        With its histories (``history=True``).
    title, source : str
        What and the platform's name; the platform file.
    what : {"dof", "supports"}
        The body's relative displacement (translations and rotations on
        separate axes), or each support's stroke and force (own axes).
    ground : mapping, optional
        Floor acceleration per DOF [m/s²] on the run's samples.
    load : ndarray, optional
        A pulse's load at the CM (n, 6) [N, N·m].

    Returns
    -------
    matplotlib.figure.Figure
    """
    panels = simulate_panels(result, what)
    r = result.response
    t = np.asarray(r.time_s, dtype=float)
    in_label, inputs = _input_curves(ground, load)
    n = len(panels) + bool(inputs)
    fig = new_figure(9.5, min(2.0 + 2.4 * max(n, 1), 22.0))
    axes = list(fig.subplots(max(n, 1), 1, sharex=True, squeeze=False)[:, 0])
    if inputs:
        ax = axes.pop(0)
        for name, a in inputs:
            m = min(len(a), len(t))
            tt, yy = _envelope(t[:m], a[:m])
            ax.plot(tt, yy, label=name, gid="input", linewidth=0.7)
        ax.set_ylabel(in_label)
        ax.set_title("input", fontsize="small", loc="left")
        _legend(ax)
        ax.grid(True, linewidth=0.3)
    if not panels:
        axes[0].text(0.5, 0.5, "nothing moves", transform=axes[0].transAxes)
    for ax, p in zip(axes, panels, strict=False):
        top = int(np.argmax([c[2] for c in p["curves"]]))  # the first on a tie
        for k, (name, y, peak, at_s) in enumerate(p["curves"]):
            big = k == top
            _history_with_peak(ax, t, name, y, peak, at_s, p["unit"], annotate=big)
        ax.set_ylabel(p["ylabel"])
        _legend(ax, p["note"])
        ax.grid(True, linewidth=0.3)
    fig.axes[-1].set_xlabel("time [s]")
    stamp(fig, title, source)
    return fig


# --- study -----------------------------------------------------------------


def _param_label(p: Any) -> str:
    """``supports[*].stiffness.z [N/m]``."""
    return f"{p.path} [{study_unit(p.target, p.component)}]"


def _band(limits: Any) -> tuple[float | None, float | None]:
    if limits is None:
        return None, None
    return limits.frequency_min_hz, limits.frequency_max_hz


def _study_line(ax: Any, fig: Any, result: Any, limits: Any) -> None:
    """One varied parameter: the six frequencies against it, the band shaded."""
    v = np.asarray(result.values, dtype=float)[:, 0]
    f = np.asarray(result.frequency_hz, dtype=float)
    ok = np.asarray(result.valid, dtype=bool)
    order = np.argsort(v[ok], kind="stable")
    for j in range(6):
        ax.plot(
            v[ok][order], f[ok, j][order], marker=".", label=f"f{j + 1}", gid="curve"
        )
    lo, hi = _band(limits)
    if lo is not None or hi is not None:
        ax.axhspan(
            lo if lo is not None else 0.0,
            hi if hi is not None else max(float(np.nanmax(f)) * 1.1, 1.0),
            color="tab:green",
            alpha=0.10,
            label="allowed band",
        )
        for b in (lo, hi):
            if b is not None:
                ax.axhline(b, color="tab:green", linewidth=1.0, gid="limit")
    ax.set_xlabel(_param_label(result.params[0]))
    ax.set_ylabel("natural frequency [Hz]")
    ax.grid(True, linewidth=0.3)
    _legend(ax)


def _study_map(ax: Any, fig: Any, result: Any) -> None:
    """Two parameters: the worst margin [%] as colour, its zero contour."""
    v = np.asarray(result.values, dtype=float)
    m = 100.0 * np.asarray(result.worst_margin, dtype=float)
    finite = m[np.isfinite(m)]
    label = "worst margin [%] (below 0: fails)"
    if finite.size == 0 and result.case_passed is not None:  # no check has a margin
        m = np.where(np.asarray(result.case_passed, dtype=bool), 100.0, -100.0)
        finite, label = m, "pass (+100) / fail (-100) [%]"
    span = float(np.max(np.abs(finite))) if finite.size else 1.0
    span = span if span > 0 else 1.0
    m = np.clip(np.where(np.isneginf(m), -span, m), -span, span)
    # a linear colour scale from -span to +span: white (the map's middle) at 0
    scale = {"cmap": "RdBu", "vmin": -span, "vmax": span}
    xs, ys = np.unique(v[:, 0]), np.unique(v[:, 1])
    if xs.size * ys.size == len(v) and xs.size > 1 and ys.size > 1:
        order = np.lexsort((v[:, 0], v[:, 1]))  # y-major, x fastest
        z = m[order].reshape(ys.size, xs.size)
        image = ax.pcolormesh(xs, ys, z, shading="nearest", **scale)
        if np.nanmin(z) < 0 < np.nanmax(z):
            ax.contour(xs, ys, z, levels=[0.0], colors="k", linewidths=1.2)
    else:
        image = ax.scatter(v[:, 0], v[:, 1], c=m, s=14, **scale)
    bar = fig.colorbar(image, ax=ax)
    bar.set_label(label)
    ax.set_xlabel(_param_label(result.params[0]))
    ax.set_ylabel(_param_label(result.params[1]))


def _study_histograms(fig: Any, result: Any, limits: Any) -> None:
    """A tolerance study: each frequency's histogram on its own range."""
    f = np.asarray(result.frequency_hz, dtype=float)
    ok = np.asarray(result.valid, dtype=bool)
    lo, hi = _band(limits)
    axes = fig.subplots(2, 3).ravel()
    for j, ax in enumerate(axes):
        x = f[ok, j]
        x = x[np.isfinite(x)]
        if x.size == 0:
            ax.text(0.5, 0.5, "no valid case", transform=ax.transAxes, ha="center")
            continue
        a, b = float(x.min()), float(x.max())
        # 5 % either side; a frequency the tolerance leaves (all but) fixed:
        # 0.1 % of it, so that its one bar is not on a round-off range
        pad = max(0.05 * (b - a), 0.001 * max(abs(a), abs(b), 1e-9))
        _, _, bars = ax.hist(x, bins=40, range=(a - pad, b + pad), color="tab:blue")
        for bar in bars:  # the cases outside the band in red
            mid = bar.get_x() + 0.5 * bar.get_width()
            if (lo is not None and mid < lo) or (hi is not None and mid > hi):
                bar.set_facecolor("tab:red")
        ax.set_xlim(a - pad, b + pad)
        for bound, word in ((lo, "min"), (hi, "max")):
            if bound is None:
                continue
            ax.axvline(bound, color="tab:red", linestyle="--", gid="limit")
            if not a - pad <= bound <= b + pad:  # off the range: say where
                side = 0.02 if bound < a else 0.98
                ax.text(
                    side,
                    0.96,
                    f"{word} {bound:g} Hz " + ("←" if bound < a else "→"),
                    transform=ax.transAxes,
                    ha="left" if bound < a else "right",
                    va="top",
                    fontsize="x-small",
                    color="tab:red",
                )
        ax.set_xlabel(f"f{j + 1} [Hz]")
        ax.set_ylabel("cases [count]")
        ax.grid(True, linewidth=0.3)


def study_figure(
    result: Any,
    limits: Any,
    title: str,
    source: str | None = None,
    *,
    histogram: bool = False,
) -> Any:
    """A study's picture: frequencies against one parameter, a map, histograms.

    One varied parameter: the six frequencies against it (the limits' band
    shaded); two with limits: the worst margin [%] as a diverging colour
    centred at 0 with its zero contour (the pass/fail border) and a colour
    bar; a tolerance study (or anything else): the histograms of the six
    frequencies, each on its own range, the band's ends drawn (or pointed
    at when off the range), counts on the y axis.
    """
    v = np.asarray(result.values, dtype=float)
    fig = new_figure(9.5, 6.0)
    if not histogram and v.shape[1] == 1:
        _study_line(fig.subplots(), fig, result, limits)
    elif (
        not histogram
        and v.shape[1] == 2
        and len(result.params) == 2
        and result.worst_margin is not None
    ):
        _study_map(fig.subplots(), fig, result)
    else:
        _study_histograms(fig, result, limits)
    stamp(fig, title, source)
    return fig
