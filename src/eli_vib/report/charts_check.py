"""The chart of ``eli-vib check --plot``: one panel per limit group.

- Each ground limit (a point against a VC/NIST/ISO curve): the field's
  standard chart, one-third-octave band RMS velocity [µm/s RMS] against the
  band centre [Hz], log-log, with the VC-A ... VC-G curves (thin, labelled),
  the limit's own curve (thick), the floor input (dashed) and the point's
  response (solid) per axis, and each axis's governing band marked (the
  worst one with its margin in words).
- Each ISO 2631 limit: the weighted value of each axis (and the vibration
  total value) as bars against the limit.
- The frequency limits: the modes on a frequency axis with the allowed band
  (green) and the avoided zones (red) shaded, a mode's own band as a bar in
  its row.

matplotlib comes in through :func:`eli_vib.report.figures.new_figure` only
(this module imports none), so importing it costs nothing. The plotted
data are the check results' (``CheckResult.bands``, ``.weighted``), the
numbers of the JSON document; every line carries a label (``"response z"``,
``"floor z"``, ``"governing z"``, ``"VC-C"``, ``"modes"``) so that a test can
read it back.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from eli_vib.checks import BandResult, CheckResult, Limits, ModeLimit
from eli_vib.checks.modal import select_mode
from eli_vib.physics import criteria
from eli_vib.report.check import FileReport, margin_text
from eli_vib.report.common import fmt
from eli_vib.report.figures import new_figure, stamp

VC_CURVES = ("VC-A", "VC-B", "VC-C", "VC-D", "VC-E", "VC-F", "VC-G")
"""The generic vibration criteria drawn on every ground panel."""

AXIS_COLOURS = {"x": "tab:blue", "y": "tab:orange", "z": "tab:green"}
"""Colour of each point axis (response solid, floor dashed)."""

PANEL_HEIGHT = 3.9
"""Height of a row of panels [in] (the figure is 9.5 in wide)."""

UM = 1e6
"""m/s to µm/s."""

Panel = Callable[[Any], None]


def check_figure(report: FileReport) -> Any:
    """The check chart of one platform file, or None when nothing is drawn.

    Parameters
    ----------
    report : FileReport
        A file's checks (with ``modal`` and ``limits`` for the frequency
        panel).

    Returns
    -------
    matplotlib.figure.Figure or None
        One panel per ground limit, per ISO 2631 limit, and one for the
        frequency limits, two to a row; None for a bad file or one without
        any of these limits.
    """
    panels = _panels(report)
    if not panels:
        return None
    cols = 1 if len(panels) == 1 else 2
    rows = math.ceil(len(panels) / cols)
    fig = new_figure(9.5, PANEL_HEIGHT * rows + 0.7)
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax, draw in zip(axes, panels, strict=False):
        draw(ax)
    for ax in axes[len(panels) :]:
        fig.delaxes(ax)
    stamp(fig, f"{report.title}: design checks", report.source)
    return fig


def empty_figure(report: FileReport) -> Any:
    """A picture saying that the file has no limit to draw (so the file exists)."""
    fig = new_figure(9.5, 2.5)
    text = "no limits to draw: no ground (VC), ISO 2631 or frequency limit is checked"
    unstable = [
        r
        for r in report.results or []
        if r.kind == "stability" and not r.passed and "not evaluated" in r.detail
    ]
    if unstable:  # its response checks were left out: say why
        text += "\n(the platform is unstable under its weight: no response exists)"
    fig.text(0.5, 0.45, text, ha="center", va="center")
    stamp(fig, f"{report.title}: design checks", report.source)
    return fig


def _panels(report: FileReport) -> list[Panel]:
    """The drawing of each panel, in order: ground, human, frequency."""
    results = report.results or []
    groups: dict[int, list[CheckResult]] = {}
    for r in results:
        if r.bands is not None:
            groups.setdefault(r.bands.group, []).append(r)
    limits = report.limits
    out: list[Panel] = []
    for g in sorted(groups):
        members = sorted(groups[g], key=lambda r: _axis_order(r.bands))
        check = limits.ground[g] if limits and g < len(limits.ground) else None
        title = (
            f"{check.point} vs {check.criterion} ({check.method})"
            if check is not None
            else members[0].name
        )
        out.append(_bind(ground_panel, members, title))
    # by name, not failures first: the same panels in the same places
    for r in sorted((r for r in results if r.weighted is not None), key=_name):
        out.append(_bind(human_panel, r))
    if report.modal is not None and limits is not None and _has_frequency(limits):
        out.append(_bind(frequency_panel, report.modal, limits))
    return out


def _bind(fn: Callable[..., None], *args: Any) -> Panel:
    return lambda ax: fn(ax, *args)


def _name(r: CheckResult) -> str:
    return r.name


def _axis_order(bands: BandResult | None) -> int:
    return "xyz".index(bands.axis) if bands is not None else 0


def _has_frequency(limits: Limits) -> bool:
    return (
        limits.frequency_min_hz is not None
        or limits.frequency_max_hz is not None
        or bool(limits.modes)
        or bool(limits.avoid)
    )


def ground_panel(ax: Any, results: Sequence[CheckResult], title: str) -> None:
    """One ground limit: band RMS velocity of floor and point, VC curves.

    ``results`` are the limit's checks, one per point axis, each with
    ``bands``.
    """
    bands = [r.bands for r in results if r.bands is not None]
    crit = bands[0].criterion
    centres = np.unique(np.concatenate([b.centre_hz for b in bands]))
    lo_hz, hi_hz = criteria.curve_range_hz(crit)
    f_lo = min(float(centres[0]), lo_hz)
    f_hi = max(float(centres[-1]), hi_hz)
    grid = criteria.third_octave_bands(f_lo, f_hi).nominal_hz
    shown: list[np.ndarray] = []
    own = UM * criteria.criterion_velocity_rms(crit, grid)
    for name in VC_CURVES:
        if name == crit:
            continue
        v = UM * criteria.criterion_velocity_rms(name, grid)
        ax.plot(grid, v, color="0.7", lw=0.8, label=name, zorder=1)
        if abs(v[-1] / own[-1] - 1) > 0.2:  # not on top of the limit's name
            ax.text(grid[-1] * 1.04, v[-1], name, fontsize="x-small", color="0.45")
        shown.append(v)
    ax.plot(grid, own, color="black", lw=2.0, label=crit, zorder=2)
    ax.text(grid[-1] * 1.04, own[-1], crit, fontsize="x-small", weight="bold")
    shown.append(own)
    for b in bands:
        colour = AXIS_COLOURS[b.axis]
        if not np.all(np.isnan(b.floor)):
            ax.plot(
                b.centre_hz, UM * b.floor, ls="--", color=colour, lw=1.0,
                label=f"floor {b.axis}", zorder=3,
            )  # fmt: skip
            shown.append(UM * b.floor)
        ax.plot(
            b.centre_hz, UM * b.response, "-o", color=colour, ms=3, lw=1.5,
            label=f"response {b.axis}", zorder=4,
        )  # fmt: skip
        shown.append(UM * b.response)
        j = b.governing
        ax.plot(
            [b.centre_hz[j]], [UM * b.response[j]], "o", ms=10, mfc="none",
            mec="red", mew=1.5, label=f"governing {b.axis}", zorder=5,
        )  # fmt: skip
    _unbounded(ax, bands)
    _velocity_limits(ax, shown)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(f_lo / 1.15, f_hi * 1.6)  # room for the curve names
    log_ticks(ax, f_lo / 1.15, f_hi * 1.6)
    ax.set_xlabel("one-third-octave band centre frequency [Hz]")
    ax.set_ylabel("velocity [µm/s RMS]")
    text, passed = governing_text(results)
    ax.set_title(
        f"{title}\n{text}", fontsize="small", color="black" if passed else "red"
    )
    ax.grid(True, which="both", lw=0.3, color="0.85")
    hidden = ("VC-", "governing", "_")
    handles = [h for h in ax.get_lines() if not h.get_label().startswith(hidden)]
    handles += [h for h in ax.get_lines() if h.get_label() == crit]
    ax.legend(
        handles=list(dict.fromkeys(handles)), fontsize="x-small", loc="lower left"
    )


def _velocity_limits(ax: Any, shown: Sequence[np.ndarray]) -> None:
    """Y range covering every finite positive value drawn (log axis)."""
    values = np.concatenate([np.ravel(v) for v in shown])
    values = values[np.isfinite(values) & (values > 0)]
    if values.size:
        ax.set_ylim(values.min() / 2, values.max() * 2)


def _unbounded(ax: Any, bands: Sequence[BandResult]) -> None:
    """Say where an undamped resonance leaves a band unbounded (not drawable)."""
    where: dict[float, list[str]] = {}
    for b in bands:
        for f in b.centre_hz[~np.isfinite(b.response)]:
            where.setdefault(float(f), []).append(b.axis)
    for f, axes in where.items():
        ax.axvline(f, color="red", lw=0.8, ls=":", label="_unbounded")
        ax.text(
            f, 0.03, f" {', '.join(axes)} unbounded", rotation=90, va="bottom",
            fontsize="x-small", transform=ax.get_xaxis_transform(), color="red",
        )  # fmt: skip


def log_ticks(ax: Any, lo: float, hi: float) -> None:
    """Plain 1-2-5 tick labels on a log frequency axis (not 10^0)."""
    decades = range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)
    ticks = [m * 10.0**e for e in decades for m in (1, 2, 5)]
    ticks = [t for t in ticks if lo <= t <= hi]
    ax.set_xticks(ticks, [fmt(t) for t in ticks])
    ax.tick_params(axis="x", which="minor", labelbottom=False)


def governing_text(results: Sequence[CheckResult]) -> tuple[str, bool]:
    """The worst axis's governing band, value, limit and margin, in words."""
    worst = max(
        (r for r in results if r.bands is not None),
        key=lambda r: float(r.bands.ratio[r.bands.governing]) if r.bands else 0.0,
    )
    b = worst.bands
    assert b is not None
    j = b.governing
    word = "pass" if worst.passed else "FAIL"
    where = f"{word}: governing band {fmt(float(b.centre_hz[j]))} Hz {b.axis}"
    limit = f"{fmt(UM * float(b.limit[j]))} µm/s"
    if not math.isfinite(float(b.response[j])):
        return f"{where}, unbounded (undamped resonance) against {limit}", False
    ratio = float(b.ratio[j])
    # far above the limit, a margin of -23,100 % reads worse than "232x"
    how = (
        f"{fmt(ratio)}x the limit"
        if ratio >= 10
        else f"margin {margin_text(worst.margin)}"
    )
    text = f"{where}, {fmt(UM * float(b.response[j]))} of {limit}, {how}"
    return text, worst.passed


def human_panel(ax: Any, r: CheckResult) -> None:
    """One ISO 2631 limit: each axis's weighted value (and a_v) against it."""
    w = r.weighted
    assert w is not None
    names = [f"{a} ({n})" for a, n in zip(w.axes, w.weightings, strict=True)]
    values = list(w.a_w)
    if w.k is not None:  # the vibration total value, k x a_w per axis
        names = [f"{n}, k={fmt(k, 3)}" for n, k in zip(names, w.k, strict=True)]
        values = [k * v for k, v in zip(w.k, values, strict=True)]
        names.append("a_v (total)")
        values.append(r.value if r.value is not None else math.nan)
    colours = ["tab:red" if not v <= (r.limit or 0.0) else "tab:blue" for v in values]
    x = np.arange(len(values))
    bars = ax.bar(x, values, color=colours, label="weighted value")
    limit = r.limit if r.limit is not None else math.nan
    ax.axhline(limit, color="black", ls="--", lw=1.2, label=f"limit {fmt(limit)}")
    for rect, v in zip(bars, values, strict=True):
        ax.annotate(
            f"{fmt(v, 3)}", (rect.get_x() + rect.get_width() / 2, v),
            ha="center", va="bottom", fontsize="x-small",
        )  # fmt: skip
    finite = [v for v in [*values, limit] if math.isfinite(v) and v > 0]
    if finite and max(finite) / min(finite) > 100:
        ax.set_yscale("log")
        ax.set_ylim(min(finite) / 3, max(finite) * 3)
    ax.set_xticks(x, names, fontsize="x-small")
    ax.set_ylabel("weighted acceleration a_w [m/s² RMS]")
    word = "pass" if r.passed else "FAIL"
    ax.set_title(f"{r.name}: {word}, margin {margin_text(r.margin)}", fontsize="small")
    ax.legend(fontsize="x-small", loc="upper left")


def frequency_panel(ax: Any, modal: Any, limits: Limits) -> None:
    """The modes against the allowed band, the modes' own bands and avoid zones."""
    f = np.asarray(modal.modes.frequency_hz, dtype=float)
    rigid = np.asarray(modal.modes.rigid, dtype=bool)
    labels = modal.modes.labels
    rows = np.arange(1, f.size + 1)
    lo, hi = limits.frequency_min_hz, limits.frequency_max_hz
    ok = _mode_passes(f, rigid, modal, limits)
    edges = [v for v in (lo, hi) if v is not None and v > 0]
    edges += [
        a.frequency_hz * (1 + s * a.margin) for a in limits.avoid for s in (-1, 1)
    ]
    edges += [v for m in limits.modes for v in (m.min_hz, m.max_hz) if v]
    edges += list(f[~rigid & (f > 0)])
    edges = [v for v in edges if v > 0]
    x_lo, x_hi = (min(edges) / 1.5, max(edges) * 1.5) if edges else (0.1, 100.0)
    if lo is not None or hi is not None:
        a, b = lo if lo is not None else x_lo, hi if hi is not None else x_hi
        ax.axvspan(a, b, color="tab:green", alpha=0.15, label="allowed band")
    for av in limits.avoid:
        a, b = av.frequency_hz * (1 - av.margin), av.frequency_hz * (1 + av.margin)
        ax.axvspan(max(a, x_lo), b, color="tab:red", alpha=0.2, label="avoid")
        ax.text(
            av.frequency_hz, 0.98, f"{av.name} {fmt(av.frequency_hz)} Hz",
            transform=ax.get_xaxis_transform(), ha="center", va="top",
            rotation=90, fontsize="x-small", color="tab:red",
        )  # fmt: skip
    for m in limits.modes:
        j = _mode_index(modal, m)
        if j is None:
            continue
        a = m.min_hz if m.min_hz is not None else x_lo
        b = m.max_hz if m.max_hz is not None else x_hi
        ax.plot([a, b], [j + 1, j + 1], color="tab:green", lw=7, alpha=0.45,
                solid_capstyle="butt", label=f"mode {j + 1} band")  # fmt: skip
    drawn = ~rigid & (f > 0)
    ax.plot(f[drawn], rows[drawn], "k|", ms=14, mew=2, label="modes")
    for i in np.flatnonzero(drawn):
        colour = "tab:green" if ok[i] else "tab:red"
        ax.plot([f[i]], [rows[i]], "o", color=colour, ms=6, zorder=5)
        ax.annotate(
            f" {fmt(float(f[i]))} Hz", (f[i], rows[i]), xytext=(6, 4),
            textcoords="offset points", fontsize="x-small", color=colour,
        )  # fmt: skip
    for i in np.flatnonzero(~drawn):
        ax.text(x_lo * 1.05, rows[i], "free (0 Hz)", va="center", color="tab:red",
                fontsize="x-small")  # fmt: skip
    ax.set_xscale("log")
    ax.set_xlim(x_lo, x_hi)
    log_ticks(ax, x_lo, x_hi)
    ax.set_ylim(f.size + 0.7, 0.3)
    ax.set_yticks(rows, [f"{i} {lab}" for i, lab in zip(rows, labels, strict=True)])
    ax.tick_params(axis="y", labelsize="x-small")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("mode")
    ax.set_title("natural frequencies against the frequency limits", fontsize="small")
    ax.grid(True, axis="x", which="both", lw=0.3, color="0.85")
    handles = {h.get_label(): h for h in ax.get_lines() + ax.patches}
    keep = [h for k, h in handles.items() if not k.startswith("_")]
    ax.legend(handles=keep[:6], fontsize="x-small", loc="lower left")


def _mode_index(modal: Any, m: ModeLimit) -> int | None:
    """The 0-based mode a mode limit selects (None: none, an input error)."""
    ref: int | str | None = m.mode if m.mode is not None else m.label
    return None if ref is None else select_mode(modal, ref)[0]


def _mode_passes(
    f: np.ndarray, rigid: np.ndarray, modal: Any, limits: Limits
) -> np.ndarray:
    """Per mode: inside the band, its own band and outside every avoid zone."""
    lo, hi = limits.frequency_min_hz, limits.frequency_max_hz
    ok = np.ones(f.size, dtype=bool)
    if lo is not None:
        ok &= f >= lo
    if hi is not None:
        ok &= f <= hi
    for av in limits.avoid:  # open band: a mode on its edge passes
        ok &= np.abs(f - av.frequency_hz) >= av.frequency_hz * av.margin
    for m in limits.modes:
        j = _mode_index(modal, m)
        if j is not None:
            ok[j] &= (m.min_hz is None or f[j] >= m.min_hz) and (
                m.max_hz is None or f[j] <= m.max_hz
            )
    return ok & ~rigid
