"""The pictures of ``seismic --plot`` and ``spectrum --plot --code/--platform``.

The drawn data are read back from the figures (``line.get_xydata()``) and
compared with independent references: the JSON of the same run (each mode's
Sa), the four branches of EN 1998-1:2004 3.2.2.2 and 3.2.2.3 written out here
with the values of its Tables 3.2 and 3.4 typed in, the periods ``1 / f``
of ``api.modal``. Matplotlib stores the plotted float64 arrays as given, so
a value drawn from the same number compares exactly; a closed form
evaluated in another order of operations agrees to a few ulp (rel 1e-12).
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from eli_vib import api
from eli_vib.errors import InputError, UsageError

pytest.importorskip("matplotlib")

ROOT = Path(__file__).resolve().parent.parent
ELI = str(ROOT / "configs" / "eli-np-platform.yaml")
AT2 = str(ROOT / "tests" / "data" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2")
G = 9.80665  # standard gravity [m/s^2]
REL = 1e-12  # the same closed form in another order of float64 operations


def en1998(t, ag, s, tb, tc, td, beta0, zeta):
    """EN 1998-1 (3.2)-(3.5) / (3.8)-(3.11): Se(T) [m/s^2], eta of (3.6)."""
    eta = max(math.sqrt(10.0 / (5.0 + 100.0 * zeta)), 0.55)
    if t <= tb:
        return ag * s * (1.0 + t / tb * (eta * beta0 - 1.0))
    if t <= tc:
        return ag * s * eta * beta0
    if t <= td:
        return ag * s * eta * beta0 * tc / t
    return ag * s * eta * beta0 * tc * td / t**2


# EN 1998-1:2004 Table 3.2 (type 1): S, TB, TC, TD; Table 3.4 (type 1
# vertical): avg/ag, TB, TC, TD
TYPE1 = {"B": (1.20, 0.15, 0.50, 2.0), "C": (1.15, 0.20, 0.60, 2.0)}
TYPE1_VERTICAL = (0.90, 0.05, 0.15, 1.0)


def axes_with_lines(fig):
    """The data axes (the secondary ``Sa [g]`` axes hold no lines)."""
    return [ax for ax in fig.axes if ax.lines]


def by_gid(ax, gid):
    return [line for line in ax.lines if line.get_gid() == gid]


def by_label(ax, label):
    (line,) = [line for line in ax.lines if line.get_label() == label]
    return line.get_xydata()


def test_each_mode_is_marked_at_the_sa_of_the_json():
    run = api.seismic(ELI)  # its seismic: section, P100 with ag 0.3 g
    data = json.loads(run.to_json())
    fig = run.figure()
    panels = axes_with_lines(fig)
    assert len(panels) == 2  # horizontal (X, Y) and vertical (Z) differ
    assert [ax.get_xlabel() for ax in panels][-1] == "period [s]"
    assert all(ax.get_ylabel() == "Sa [m/s²]" for ax in panels)
    titles = [ax.get_title(loc="left") for ax in panels]
    assert titles[0].startswith("horizontal (X, Y)") and titles[1].startswith(
        "vertical (Z)"
    )
    groups = (("X", "Y"), ("Z",))
    marked = 0
    for ax, dirs in zip(panels, groups, strict=True):
        for mode in data["modes"]:
            values = [
                mode["sa_m_s2"][d] for d in dirs if mode["sa_m_s2"][d] is not None
            ]
            lines = by_gid(ax, f"mode {mode['mode']}")
            if not values:  # the panel's directions do not load the mode
                assert not lines
                continue
            (line,) = lines
            (x, y), *rest = line.get_xydata()
            assert not rest
            assert x == mode["period_s"]
            assert y == values[0] and all(v == values[0] for v in values)
            marked += 1
            # the marker lies on the curve of the mode's own damping
            (curve,) = [
                c
                for c in ax.lines
                if c.get_label().startswith(f"ζ = {100 * mode['damping']:.3g} %")
            ]
            tt, sa = curve.get_xydata().T
            assert np.interp(x, tt, sa) == pytest.approx(y, rel=2e-3)  # sampled
    # X and Y load modes 1, 2, 5, 6 of the example, Z mode 3; mode 4 (yaw) none
    assert marked == 5
    text = " ".join(t.get_text() for ax in panels for t in ax.texts)
    assert "TB" in text and "TD" in text
    legend = [t.get_text() for t in panels[0].get_legend().get_texts()]
    assert "mode 1 Y: T 0.824 s, Sa 7.45 m/s²" in legend  # rounded JSON values


def test_the_drawn_ec8_spectra_are_en1998_closed_forms():
    ag, zeta = 0.2 * G, 0.03
    run = api.seismic(
        ELI, code="EC8", spectrum_type=1, ground="C", ag="0.2g", damping=zeta
    )
    horizontal, vertical = axes_with_lines(run.figure())
    s, tb, tc, td = TYPE1["C"]
    ratio, tbv, tcv, tdv = TYPE1_VERTICAL
    for ax, params in (
        (horizontal, (ag, s, tb, tc, td, 2.5)),
        (vertical, (ratio * ag, 1.0, tbv, tcv, tdv, 3.0)),
    ):
        curves = [c for c in ax.lines if c.get_label().startswith("ζ = 3 %")]
        assert len(curves) == 1  # one damping ratio for every mode
        tt, sa = curves[0].get_xydata().T
        corners = params[2:5]
        for name, t in zip(("TB", "TC", "TD"), corners, strict=True):
            (line,) = by_gid(ax, name)
            assert line.get_xdata()[0] == t
            assert t in tt  # the corners are drawn points, not cut
        # every branch: the rise, the plateau, 1/T, 1/T^2 (and T = 0: a S)
        picks = [
            0.0,
            0.5 * corners[0],
            *corners,
            0.5 * (corners[1] + corners[2]),
            1.5 * corners[2],
            3.9,
        ]
        for t in picks:
            k = int(np.argmin(np.abs(tt - t)))
            assert sa[k] == pytest.approx(en1998(tt[k], *params, zeta), rel=REL)
        # and the analysis read the same closed form at each marked mode
        for line in ax.lines:
            if (line.get_gid() or "").startswith("mode "):
                ((x, y),) = line.get_xydata()
                assert y == pytest.approx(en1998(x, *params, zeta), rel=REL)


def test_the_spectrum_overlay_is_ec8_at_the_record_dampings():
    run = api.spectrum(
        AT2,
        damping="0.02,0.05",
        code="EC8",
        spectrum_type=1,
        ground="B",
        ag="0.25g",
        importance=1.2,
    )
    data = json.loads(run.to_json())
    psa_ax, sd_ax = axes_with_lines(run.figure())
    assert psa_ax.get_ylabel() == "Sa [m/s²]" and sd_ax.get_ylabel() == "SD [m]"
    ag = 0.25 * G * 1.2  # the importance factor scales ag (EN 1998-1 3.2.1(3))
    s, tb, tc, td = TYPE1["B"]
    ratio, tbv, tcv, tdv = TYPE1_VERTICAL
    t = np.array(data["periods_s"])
    for i, zeta in enumerate((0.02, 0.05)):
        pct = f"{100 * zeta:.3g} %"
        rec = by_label(psa_ax, f"record ζ = {pct}")
        assert np.array_equal(rec[:, 1], data["psa_m_s2"][i])
        for key, params in (
            ("horizontal", (ag, s, tb, tc, td, 2.5)),
            ("vertical", (ratio * ag, 1.0, tbv, tcv, tdv, 3.0)),
        ):
            want = [en1998(x, *params, zeta) for x in t]
            drawn = by_label(psa_ax, f"EC8 {key} ζ = {pct}")
            assert np.array_equal(drawn[:, 0], t)
            np.testing.assert_allclose(drawn[:, 1], want, rtol=REL)
            np.testing.assert_allclose(
                data["code_psa"][f"{key}_m_s2"][i], want, rtol=REL
            )
    assert data["code_psa"]["spectrum"]["ground"] == "B"
    # the CSV: the record's columns unchanged, the code's appended (10 digits)
    header, *rows = run.to_csv().splitlines()
    cols = header.split(",")
    assert cols[:9] == api.spectrum(AT2, damping="0.02,0.05").to_csv().split("\n")[
        0
    ].split(",")
    j = cols.index("code_horizontal_m_s2_zeta0.05")
    got = [float(r.split(",")[j]) for r in rows]
    want = [en1998(x, ag, s, tb, tc, td, 2.5, 0.05) for x in t]
    np.testing.assert_allclose(got, want, rtol=1e-9)  # printed to 10 digits
    assert "Code spectrum EN 1998-1 type 1, ground B" in run.to_table(color=False)


def test_the_platform_periods_marked_are_modal_periods():
    run = api.spectrum(AT2, platform=ELI)
    modal = api.modal(ELI)
    periods = 1.0 / modal.frequencies_hz
    data = json.loads(run.to_json())
    assert data["platform_periods_s"] == pytest.approx(periods, rel=1e-15)
    assert [m["label"] for m in data["platform"]["modes"]] == list(
        modal.result.modes.labels
    )
    for ax in axes_with_lines(run.figure()):  # PSA and SD panels
        for k, period in enumerate(periods, start=1):
            (line,) = by_gid(ax, f"platform mode {k}")
            assert line.get_xdata()[0] == pytest.approx(period, rel=1e-15)
    # the record's PSA at the periods: that of a spectrum at just those periods
    listed = ",".join(repr(float(p)) for p in periods)
    alone = json.loads(api.spectrum(AT2, periods=listed).to_json())
    order = np.argsort(periods)  # a listed grid is sorted
    at = {alone["periods_s"][n]: alone["psa_m_s2"][0][n] for n in range(6)}
    for j in order:
        assert data["platform"]["modes"][j]["psa_m_s2"] == [at[periods[j]]]
    assert "code_psa" not in data  # no code asked for
    assert inputs_named(run.inputs) == {Path(AT2).name, Path(ELI).name}


def inputs_named(inputs):
    return {Path(p).name for p in inputs if p}


def test_without_code_or_platform_the_outputs_are_unchanged():
    from eli_vib.report import spectrum as report

    run = api.spectrum(AT2, damping="0.05")
    payload = json.loads(run.to_json())
    assert not {"code_psa", "platform_periods_s", "platform"} & set(payload)
    assert run.to_csv() == report.spectrum_csv(run.result)
    assert run.to_table(color=False) == report.spectrum_table(
        run.result, run.source, color=False
    )
    (psa_ax, _) = axes_with_lines(run.figure())
    assert [c.get_label() for c in psa_ax.lines] == ["record ζ = 5 %"]


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"ag": "0.3g"}, "--ag applies to a code spectrum: give --code EC8 or P100"),
        ({"ground": "B"}, "--ground applies to a code spectrum"),
        ({"code": "CSV"}, "--code CSV: the spectrum of a record is compared with"),
        ({"code": "EC8", "ground": "B"}, "no design ground acceleration: give --ag"),
        ({"code": "EC8", "ag": "0.3g"}, "EC8 needs a ground type"),
        ({"code": "EC8", "ground": "B", "ag": "abc"}, "--ag abc"),
        ({"code": "P100", "ag": "0.3g", "tc_s": 1.3}, "P100 TC = 1.3 s is not one"),
        (
            {"code": "EC8", "ground": "B", "ag": 2.0, "tb_s": 0.8, "tc_s": 0.5},
            "corner periods must be 0 < TB <= TC <= TD",
        ),
    ],
)
def test_bad_code_options_are_one_line_usage_errors(options, message):
    with pytest.raises(UsageError) as err:
        api.spectrum(AT2, **options)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def test_a_bad_platform_is_one_line(tmp_path):
    with pytest.raises((UsageError, InputError)) as err:
        api.spectrum(AT2, platform=str(tmp_path / "missing.yaml"))
    assert "missing.yaml" in str(err.value) and "\n" not in str(err.value)
    bad = tmp_path / "bad.yaml"
    bad.write_text("mass: -3\n")
    with pytest.raises(InputError) as err:
        api.spectrum(AT2, platform=str(bad))
    assert str(err.value).startswith(f"{bad}:")


def test_the_platform_seismic_section_fills_the_code_and_a_low_ag_is_warned():
    # --code P100 with the platform: ag 0.3 g and TC 1.6 s from its seismic:
    run = api.spectrum(AT2, code="P100", platform=ELI)
    assert run.code is not None
    assert run.code.horizontal.a_m_s2 == pytest.approx(0.30 * G, rel=1e-15)
    assert run.code.horizontal.tc_s == 1.6  # P100-1/2013 Table 3.1 for TC 1.6
    lines: list[str] = []
    api.spectrum(AT2, code="EC8", ground="A", ag=0.5, note=lines.append)
    assert any(re.match(r"warning: --ag 0\.5: .*g", line) for line in lines)


def test_the_pictures_are_the_same_for_the_same_input(tmp_path):
    from eli_vib.report.figures import svg_text

    def drawn(make):
        # matplotlib names its <defs> with a random salt unless
        # rcParams["svg.hashsalt"] is set: compare the drawing, ids aside
        return re.sub(r'(id="|#)[A-Za-z0-9_]+', r"\1ID", svg_text(make().figure()))

    seismic = lambda: api.seismic(ELI)  # noqa: E731
    spectrum = lambda: api.spectrum(AT2, code="P100", platform=ELI)  # noqa: E731
    assert drawn(seismic) == drawn(seismic)
    assert drawn(spectrum) == drawn(spectrum)
    path = tmp_path / "s.svg"
    api.seismic(ELI).plot(path)
    head = path.read_text()[:4000]
    assert "<svg" in head and "dc:date" not in head  # no date in the file
    api.seismic(ELI).plot(tmp_path / "s.png")
    assert (tmp_path / "s.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match=r"must end in \.png or \.svg"):
        api.seismic(ELI).plot(tmp_path / "s.pdf")


@pytest.mark.parametrize("code", ["CSV", "record"])
def test_a_table_or_record_spectrum_is_one_panel_with_the_modes_on_it(tmp_path, code):
    table = tmp_path / "spectrum.csv"
    table.write_text("period,sa (g)\n0.0,0.3\n0.5,0.75\n1.0,0.5\n4.0,0.1\n")
    file = str(table) if code == "CSV" else AT2
    run = api.seismic(
        ELI, code=code, spectrum_file=file, directions=["X", "Z"], damping=0.05
    )
    data = json.loads(run.to_json())
    (ax,) = axes_with_lines(run.figure())  # one spectrum for every direction
    assert ax.get_title(loc="left").startswith("all directions (X, Z)")
    assert not by_gid(ax, "TB")  # no corner periods outside a code
    n = 0
    for mode in data["modes"]:
        values = [v for v in mode["sa_m_s2"].values() if v is not None]
        lines = by_gid(ax, f"mode {mode['mode']}")
        assert len(lines) == (1 if values else 0)
        if values:
            assert tuple(lines[0].get_xydata()[0]) == (mode["period_s"], values[0])
            n += 1
    assert n >= 2  # X and Z load modes of the example
    if code == "CSV":  # the table drawn over its own periods, eta-scaled
        (curve,) = [c for c in ax.lines if c.get_label().startswith("ζ = 5 %")]
        tt, sa = curve.get_xydata().T
        assert (tt[0], tt[-1]) == (0.0, 4.0)
        k = int(np.argmin(np.abs(tt - 0.5)))
        assert sa[k] == pytest.approx(0.75 * G, rel=REL)  # at 5 %, eta = 1


def test_an_unstable_mode_has_no_period_to_mark():
    tall = str(ROOT / "configs" / "tall-table.yaml")  # tips over under its weight
    lines: list[str] = []
    run = api.spectrum(AT2, platform=tall, note=lines.append)
    data = json.loads(run.to_json())
    assert data["platform_periods_s"][0] == "inf"  # strict JSON: no Infinity
    assert data["platform"]["modes"][0]["psa_m_s2"] == [None]
    assert any("mode 1" in line and "no period" in line for line in lines)
    psa_ax, _ = axes_with_lines(run.figure())
    assert not by_gid(psa_ax, "platform mode 1")
    assert len(by_gid(psa_ax, "platform mode 2")) == 1
    assert "no period (a free or unstable mode)" in run.to_table(color=False)
