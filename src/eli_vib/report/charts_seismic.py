"""Pictures of ``seismic --plot`` and ``spectrum --plot``.

:func:`seismic_figure`: the design spectra a response-spectrum analysis used,
one panel per spectrum (horizontal X, Y and vertical Z differ for the codes),
Sa [m/s²] against period [s], one curve per distinct modal damping ratio
(eta-scaled as the code does), each mode's period marked with the Sa the
analysis read (a marker labelled ``mode k``, the value of the JSON's
``modes[k].sa_m_s2``), the corner periods TB, TC, TD drawn faintly.

:func:`spectrum_figure`: a record's PSA (and SD) per damping ratio, with a
code's elastic spectra at the same damping ratios and a platform's periods.

matplotlib comes only through :func:`eli_vib.report.figures.new_figure`.
Every plotted line carries a ``gid`` (``mode 3``, ``platform mode 2``) or a
label (``ζ = 5 %``), so its data can be read back from the figure.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import STANDARD_GRAVITY
from eli_vib.physics.code_spectra import EC8_CODE_RANGE_S, CodeSpectrum, TableSpectrum
from eli_vib.report.figures import new_figure, stamp
from eli_vib.report.spectrum_code import CodeOverlay, PlatformPeriods, code_text

if TYPE_CHECKING:  # annotations only: spectrum does not load the seismic analysis
    from eli_vib.analysis.seismic import SeismicResult
    from eli_vib.analysis.spectrum import SpectrumResult
    from eli_vib.design import SpectrumLike

CURVE_POINTS = 401
"""Periods of a drawn code or table spectrum (corner periods added)."""
RECORD_POINTS = 201
"""Periods of a drawn record spectrum (each one a response history)."""
SA_LABEL = "Sa [m/s²]"
PERIOD_LABEL = "period [s]"
_COLORS = tuple(f"C{i}" for i in range(10))


def _pct(zeta: float, digits: int = 3) -> str:
    return f"{100 * zeta:.{digits}g} %"


def _digits(zetas: Sequence[float]) -> int:
    """Significant digits that tell the damping ratios apart (3, up to 6)."""
    for digits in range(3, 7):
        if len({_pct(z, digits) for z in zetas}) == len(zetas):
            return digits
    return 6


def _g_axis(ax: Any) -> None:
    """A right-hand axis of the same values in g."""
    g = STANDARD_GRAVITY
    sec = ax.secondary_yaxis("right", functions=(lambda a: a / g, lambda a: a * g))
    sec.set_ylabel("Sa [g]")


def _panels(
    result: SeismicResult, spectra: Mapping[str, SpectrumLike]
) -> list[tuple[list[str], SpectrumLike]]:
    """The loaded directions grouped by the spectrum they share."""
    groups: list[tuple[list[str], SpectrumLike]] = []
    for d in result.directions:
        for dirs, s in groups:
            if s is spectra[d]:
                dirs.append(d)
                break
        else:
            groups.append(([d], spectra[d]))
    return groups


def _describe(result: SeismicResult, dirs: list[str]) -> str:
    """The panel's title: the directions and the spectrum."""
    where = (
        "vertical"
        if dirs == ["Z"]
        else "horizontal"
        if "Z" not in dirs
        else "all directions"
    )
    d = result.description
    code = d.get("code")
    if code in ("EC8", "P100"):
        text = code_text(d)
    elif code == "CSV":
        text = f"table {d.get('file')} (5 %, eta-scaled per mode)"
    else:
        text = f"response spectrum of {d.get('record', d.get('file'))}"
    return f"{where} ({', '.join(dirs)}): {text}"


def _periods(spectrum: SpectrumLike, longest: float) -> np.ndarray:
    """The periods a spectrum is drawn at [s]."""
    if isinstance(spectrum, TableSpectrum):
        lo, hi = float(spectrum.periods_s[0]), float(spectrum.periods_s[-1])
        return np.union1d(np.linspace(lo, hi, CURVE_POINTS), spectrum.periods_s)
    top = max(EC8_CODE_RANGE_S, 1.15 * longest)
    if isinstance(spectrum, CodeSpectrum):
        corners = [spectrum.tb_s, spectrum.tc_s, spectrum.td_s]
        return np.union1d(np.linspace(0.0, top, CURVE_POINTS), corners)
    return np.linspace(0.0, top, RECORD_POINTS)


def seismic_figure(
    result: SeismicResult,
    spectra: Mapping[str, SpectrumLike],
    title: str,
    source: str | None = None,
) -> Any:
    """The design spectra used and each mode's period marked with its Sa.

    Parameters
    ----------
    result : SeismicResult
        The analysis (periods, damping and Sa of each mode per direction).
    spectra : mapping of {"X", "Y", "Z"} to a spectrum
        The spectrum of each loaded direction (``SeismicCase.spectra``).
    title : str
        The platform's name.
    source : str, optional
        The platform file.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per distinct spectrum (then the ``Sa [g]`` axes); in each, a
        line per distinct damping ratio labelled ``ζ = 5 % (modes 1, 2)``, a
        marker line per mode with ``gid`` ``mode k`` at ``(T_k, Sa_k)``, and
        the corner periods (``gid`` ``TB``, ``TC``, ``TD``).
    """
    panels = _panels(result, spectra)
    fig = new_figure(9.5, 0.9 + 3.4 * len(panels))
    axes = fig.subplots(len(panels), 1, squeeze=False)[:, 0]
    for ax, (dirs, spectrum) in zip(axes, panels, strict=True):
        _seismic_panel(ax, result, dirs, spectrum)
        ax.set_title(_describe(result, dirs), fontsize="small", loc="left")
    axes[-1].set_xlabel(PERIOD_LABEL)
    stamp(fig, f"Design spectra and the modes' periods: {title}", source)
    return fig


def _seismic_panel(
    ax: Any, result: SeismicResult, dirs: list[str], spectrum: SpectrumLike
) -> None:
    """One spectrum: a curve per damping ratio, the modes on them, the corners."""
    sa = np.array([result.sa_m_s2[d] for d in dirs])  # (n_dirs, n_modes)
    loaded = [int(j) for j in np.flatnonzero(np.any(np.isfinite(sa), axis=0))]
    periods = result.period_s
    longest = float(np.max(periods[loaded], initial=0.0))
    t = _periods(spectrum, longest)
    zetas = sorted({float(result.damping[j]) for j in loaded}) or [0.05]
    curves, markers = [], []
    top = 0.0
    digits = _digits(zetas)
    for i, zeta in enumerate(zetas):
        modes = [j for j in loaded if float(result.damping[j]) == zeta]
        which = ", ".join(str(j + 1) for j in modes)
        label = f"ζ = {_pct(zeta, digits)}" + (
            f" (mode{'s' if len(modes) > 1 else ''} {which})" if modes else ""
        )
        curve = spectrum.sa(t, np.full(t.shape, zeta))
        (line,) = ax.plot(t, curve, color=_COLORS[i % 10], lw=1.4, label=label)
        top = max(top, float(np.max(curve, initial=0.0)))
        curves.append(line)
        for j in modes:
            markers.append(
                _mark_mode(ax, j, result.labels[j], float(periods[j]), sa[:, j], i)
            )
    _stagger(ax, markers)
    if isinstance(spectrum, CodeSpectrum):
        _corners(ax, spectrum)
    ax.set_xlim(float(t[0]), float(t[-1]))
    ax.set_ylim(0.0, 1.3 * top if top > 0 else 1.0)  # room for the labels
    ax.set_ylabel(SA_LABEL)
    ax.grid(True, linewidth=0.3)
    markers.sort(key=lambda line: int(line.get_gid().split()[1]))
    ax.legend(handles=curves + markers, fontsize="x-small", loc="upper right")
    _g_axis(ax)


def _corners(ax: Any, spectrum: CodeSpectrum) -> None:
    """The corner periods TB, TC, TD: faint dotted lines, named at the foot."""
    for name, tc in (
        ("TB", spectrum.tb_s),
        ("TC", spectrum.tc_s),
        ("TD", spectrum.td_s),
    ):
        ax.axvline(tc, color="0.6", lw=0.7, ls=":", gid=name, label=f"_{name}")
        ax.text(
            tc,
            0.01,
            f" {name}",
            transform=ax.get_xaxis_transform(),
            fontsize="x-small",
            color="0.45",
            va="bottom",
        )


def _mark_mode(ax: Any, j: int, dof: str, period: float, sa: np.ndarray, i: int) -> Any:
    """Mode ``j+1``'s marker at (T, Sa), Sa as the analysis read it.

    Its legend entry says the mode, its DOF, T and Sa.
    """
    value = float(sa[np.isfinite(sa)][0])  # the same spectrum in each direction
    (line,) = ax.plot(
        [period],
        [value],
        marker="o",
        ls="none",
        color=_COLORS[i % 10],
        markeredgecolor="black",
        markersize=6,
        gid=f"mode {j + 1}",
        label=f"mode {j + 1} {dof}: T {period:.3g} s, Sa {value:.3g} m/s²",
    )
    return line


def _stagger(ax: Any, markers: list[Any]) -> None:
    """Number the markers, staggered so that close periods stay readable."""
    order = sorted(markers, key=lambda line: float(line.get_xydata()[0, 0]))
    for n, marker in enumerate(order):
        x, y = marker.get_xydata()[0]
        ax.annotate(
            marker.get_gid().split()[1],
            (x, y),
            xytext=(5 + 4 * (n % 2), 7 + 9 * (n % 3)),
            textcoords="offset points",
            fontsize="x-small",
            arrowprops={"arrowstyle": "-", "color": "0.5", "lw": 0.5},
        )


def spectrum_figure(
    result: SpectrumResult,
    title: str,
    source: str | None = None,
    code: CodeOverlay | None = None,
    platform: PlatformPeriods | None = None,
) -> Any:
    """A record's PSA and SD, with a code's spectra and a platform's periods.

    Returns
    -------
    matplotlib.figure.Figure
        Axes 0: PSA [m/s²] per damping ratio (label ``record ζ = 5 %``), the
        code's horizontal and vertical Sa at the same ratios (``EC8
        horizontal ζ = 5 %``); axes 1: SD [m]; in both, a vertical line per
        platform mode (``gid`` ``platform mode k``) at its period; then the
        ``Sa [g]`` axes.
    """
    s = result.spectrum
    t = s.periods_s
    fig = new_figure(9.5, 7.0)
    ax_a, ax_d = fig.subplots(2, 1, sharex=True)
    handles = []
    for i, zeta in enumerate(s.damping):
        color = _COLORS[i % 10]
        z = _pct(float(zeta))
        handles += ax_a.plot(
            t, s.psa_m_s2[i], color=color, lw=1.3, label=f"record ζ = {z}"
        )
        ax_d.plot(t, s.sd_m[i], color=color, lw=1.3, label=f"record ζ = {z}")
    if code is not None:
        sa = code.sa(t, s.damping)
        for key, style in (("horizontal", "--"), ("vertical", ":")):
            for i, zeta in enumerate(s.damping):
                handles += ax_a.plot(
                    t,
                    sa[key][i],
                    color=_COLORS[i % 10],
                    ls=style,
                    lw=1.2,
                    label=f"{code.name} {key} ζ = {_pct(float(zeta))}",
                )
        ax_a.set_title(code_text(code.description), fontsize="small", loc="left")
    if platform is not None:
        handles += _platform_lines((ax_a, ax_d), platform)
    ax_a.set_ylabel(SA_LABEL)
    ax_d.set_ylabel("SD [m]")
    ax_d.set_xlabel(PERIOD_LABEL)
    top = max(
        (
            float(np.nanmax(line.get_ydata()))
            for line in ax_a.lines
            if not line.get_gid()
        ),
        default=0.0,
    )  # the spectra, not the platform's lines (in axes units)
    ax_a.set_ylim(0.0, 1.2 * top if top > 0 else 1.0)  # room for the mode labels
    if t.size and float(t.min()) > 0:
        ax_a.set_xscale("log")
    ax_d.set_ylim(bottom=0.0)
    for ax in (ax_a, ax_d):
        ax.grid(True, which="both", linewidth=0.3)
    # the legend where SD leaves room (short periods); it names both panels' lines
    ax_d.legend(handles=handles, fontsize="x-small", loc="upper left")
    _g_axis(ax_a)
    stamp(fig, f"Response spectrum: {title}", source)
    return fig


def _platform_lines(axes: Sequence[Any], platform: PlatformPeriods) -> list[Any]:
    """A faint vertical line per mode at its period, labelled ``k label``."""
    handles: list[Any] = []
    finite = [
        j for j in range(len(platform.period_s)) if np.isfinite(platform.period_s[j])
    ]
    for n, j in enumerate(sorted(finite, key=lambda j: float(platform.period_s[j]))):
        period = float(platform.period_s[j])
        for ax in axes:
            line = ax.axvline(
                period,
                color="0.35",
                lw=0.8,
                ls="-.",
                gid=f"platform mode {j + 1}",
                label=f"periods of {platform.title}" if not handles else "_",
            )
            if not handles:
                handles.append(line)
        axes[0].text(
            period,
            0.99 - 0.055 * (n % 4),
            f" {j + 1} {platform.labels[j]}",
            transform=axes[0].get_xaxis_transform(),
            fontsize="x-small",
            color="0.3",
            va="top",
        )
    return handles
