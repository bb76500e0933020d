"""The response at operating frequencies: ``sweep --at-hz`` / ``--at-rpm``.

The platform is a flat table (springs at the CM height, h = 0), so that a
vertical force at the CM moves Z only, as one DOF of mass m, stiffness 4 kz
and damping 4 cz: ``Z = F / (k - m w^2 + i w c)``, by hand. Each support's
stroke is then Z and its force ``(kz + i w cz) Z``.

Harmonic convention (docs/sweep.md): ``x(t) = Re(X e^{i w t})``, a phase is
a lead. At the undamped natural frequency ``w_n = sqrt(k/m)`` the real part
of the dynamic stiffness vanishes, so ``Z = F / (i w c)`` lags the force by
exactly 90 degrees: a force of phase +30 gives Z of phase -60.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from eli_vib.api._sweep import OperatingRun, sweep
from eli_vib.errors import EliVibError

MASS = 1200.0
KZ, CZ = 2.5e5, 900.0  # each of four supports [N/m], [N s/m]
K, C = 4 * KZ, 4 * CZ
F_N = math.sqrt(K / MASS) / (2 * math.pi)  # undamped bounce [Hz]


def platform(excitations: str = "") -> str:
    return (
        "name: table\n"
        f"body: {{mass: {MASS}, radii_of_gyration: {{x: 1.0, y: 1.3, z: 1.6}}}}\n"
        "supports:\n"
        "  - {name: s1, position: [1.2, 0.7, 0.0], stiffness: {x: 1.0e5, y: 1.4e5, "
        f"z: {KZ}}}, damping: {{x: 300, y: 450, z: {CZ}}}}}\n"
        "  - {name: s2, position: [-1.2, 0.7, 0.0], stiffness: {x: 1.0e5, y: 1.4e5, "
        f"z: {KZ}}}, damping: {{x: 300, y: 450, z: {CZ}}}}}\n"
        "  - {name: s3, position: [-1.2, -0.7, 0.0], stiffness: {x: 1.0e5, y: 1.4e5, "
        f"z: {KZ}}}, damping: {{x: 300, y: 450, z: {CZ}}}}}\n"
        "  - {name: s4, position: [1.2, -0.7, 0.0], stiffness: {x: 1.0e5, y: 1.4e5, "
        f"z: {KZ}}}, damping: {{x: 300, y: 450, z: {CZ}}}}}\n"
        "gravity_stiffness: false\n"
        "points:\n  top: [0.0, 0.0, 0.0]\n"
        + ("excitations:\n" + excitations if excitations else "")
    )


def write(tmp_path, text: str) -> str:
    path = tmp_path / "p.yaml"
    path.write_text(text)
    return str(path)


def quiet(line: str) -> None:
    pass


def hand_z(f_hz, force: complex = 1.0):
    w = 2 * np.pi * np.asarray(f_hz, dtype=float)
    return force / (K - MASS * w**2 + 1j * w * C)


def test_at_hz_against_the_one_dof_by_hand(tmp_path):
    f = write(tmp_path, platform())
    at = [F_N, 25.0, 50.0]
    run = sweep(f, force="Fz", amplitude=500.0, at_hz=at, note=quiet)
    assert isinstance(run, OperatingRun)
    doc = json.loads(run.to_json())
    entries = doc["operating"]
    assert [e["frequency_hz"] for e in entries] == at  # in the order given
    assert set(entries[0]) == {"frequency_hz", "response", "points", "supports"}
    z = hand_z(at, 500.0)
    w = 2 * np.pi * np.array(at)
    for e, zk, wk in zip(entries, z, w, strict=True):
        got = e["response"]["Z"]
        # one complex division each side; 1e-10 covers the modal summation
        assert got["amplitude"] == pytest.approx(abs(zk), rel=1e-10)
        assert got["phase_deg"] == pytest.approx(math.degrees(np.angle(zk)), abs=1e-8)
        assert e["response"]["X"]["amplitude"] == 0  # Fz at the CM, h = 0
        acc = e["points"]["top"]["acceleration"]["z"]
        assert acc["amplitude"] == pytest.approx(wk**2 * abs(zk), rel=1e-10)
        s1 = e["supports"]["s1"]
        assert s1["deformation"]["z"]["amplitude"] == pytest.approx(abs(zk), rel=1e-10)
        force = (KZ + 1j * wk * CZ) * zk
        assert s1["force"]["z"]["amplitude"] == pytest.approx(abs(force), rel=1e-10)
        assert s1["force"]["z"]["phase_deg"] == pytest.approx(
            math.degrees(np.angle(force)), abs=1e-8
        )


def test_phase_convention_hand_case(tmp_path):
    # F = 500 cos(w t + 30 deg): at w_n the response lags the force by 90
    # degrees exactly (Z = F / (i w c)); far below, it is in phase (+30).
    ex = "  - {force: Fz, amplitude: 500, phase: 30}\n"
    run = sweep(write(tmp_path, platform(ex)), at_hz=[F_N, 0.01 * F_N], note=quiet)
    at_n, low = (e["response"]["Z"] for e in json.loads(run.to_json())["operating"])
    assert at_n["phase_deg"] == pytest.approx(-60.0, abs=1e-9)
    assert at_n["amplitude"] == pytest.approx(500 / (2 * math.pi * F_N * C), rel=1e-10)
    # 1e-4 of the way to resonance: the phase is 30 - atan(2 zeta r / (1 - r^2))
    zeta = C / (2 * math.sqrt(K * MASS))
    lag = math.degrees(math.atan2(2 * zeta * 0.01, 1 - 0.01**2))
    assert low["phase_deg"] == pytest.approx(30.0 - lag, abs=1e-9)
    # the time signal: z(t) = Re(Z e^{i w t}) peaks at w t = 60 deg after the
    # force's peak at w t = -30 deg: 90 deg (a quarter period) later
    zc = at_n["amplitude"] * np.exp(1j * np.radians(at_n["phase_deg"]))
    wt = np.radians(np.arange(-180.0, 180.0, 0.5))
    assert np.degrees(wt[np.argmax((zc * np.exp(1j * wt)).real)]) == pytest.approx(60.0)


def test_at_hz_equals_the_sweep_at_that_frequency(tmp_path):
    f = write(
        tmp_path, platform("  - {force: Fz, at: [0.3, 0.2, 0.0], amplitude: 200}\n")
    )
    full = sweep(f, f_from_hz=0.0, f_to_hz=50.0, points=51, log=False, note=quiet)
    k = int(np.flatnonzero(full.result.frequency_hz == 25.0)[0])
    one = sweep(f, at_hz=[25.0], note=quiet)
    np.testing.assert_allclose(
        one.result.response[0], full.result.response[k], rtol=1e-12
    )
    for name in ("s1", "s3"):
        np.testing.assert_allclose(
            one.result.supports[name]["force"][0],
            full.result.supports[name]["force"][k],
            rtol=1e-12,
        )


def test_frequency_hz_of_an_excitation_gives_rows_in_a_sweep(tmp_path):
    ex = "  - {force: Fz, amplitude: 500, frequency_hz: 25}\n"
    f = write(tmp_path, platform(ex))
    run = sweep(f, points=50, note=quiet)
    doc = json.loads(run.to_json())
    (entry,) = doc["operating"]
    assert entry["frequency_hz"] == 25.0
    z = hand_z(25.0, 500.0)
    assert entry["response"]["Z"]["amplitude"] == pytest.approx(abs(z), rel=1e-10)
    table = run.to_table(color=False)
    assert "At the excitations' operating frequencies" in table
    assert "  25  " in table and f"{abs(z):.4g}" in table


def test_at_rpm_and_the_speed(tmp_path):
    run = sweep(write(tmp_path, platform()), force="Fz", at_rpm=[1500], note=quiet)
    (entry,) = json.loads(run.to_json())["operating"]
    assert entry["frequency_hz"] == 25.0 and entry["speed_rpm"] == 1500.0
    assert "25 (1500 rpm)" in run.to_table(color=False)
    csv_rows = run.to_csv().splitlines()
    assert csv_rows[0].startswith("frequency_hz,speed_rpm,X_amplitude [m]")
    assert csv_rows[1].startswith("25,1500,")


@pytest.mark.parametrize(
    ("kw", "message"),
    [
        (
            {"f_from_hz": 25.0, "f_to_hz": 25.0},
            "--from and --to are both 25 Hz: for the response at one frequency use "
            "--at-hz 25",
        ),
        ({"points": 1}, "--points must be from 2: for the response at given"),
        ({"at_hz": [25.0], "f_from_hz": 1.0}, "--at-hz/--at-rpm give the frequencies"),
        ({"at_hz": [25.0], "at_rpm": [1500.0]}, "give one of --at-hz and --at-rpm"),
        ({"at_hz": [0.0]}, "--at-hz: each value must be > 0"),
        ({"at_rpm": [-60.0]}, "--at-rpm: each value must be > 0"),
        ({"at_hz": [float("nan")]}, "--at-hz: each value must be > 0"),
        ({"at_hz": []}, "--at-hz: give 1 to"),
        ({"at_hz": "25,abc"}, "--at-hz 25,abc: not a number: 'abc' (give e.g. 25,50)"),
        ({"at_rpm": "1500,"}, "--at-rpm 1500,: not a number: ''"),
    ],
)
def test_refused_in_one_line(tmp_path, kw, message):
    f = write(tmp_path, platform())
    with pytest.raises(EliVibError) as err:
        sweep(f, force="Fz", note=quiet, **kw)
    assert err.value.exit_code == 2
    assert message in str(err.value) and "\n" not in str(err.value)


def test_unbalance_takes_speed_not_frequency(tmp_path):
    ex = "  - {kind: unbalance, mass_eccentricity: 0.01, axis: z, frequency_hz: 25}\n"
    with pytest.raises(
        EliVibError, match=r"p.yaml:12:5: excitations\[0\]: .*give speed_rpm"
    ):
        sweep(write(tmp_path, platform(ex)), note=quiet)


def test_one_speed_of_an_unbalance_is_an_operating_row(tmp_path):
    # speed_rpm: one value -> an operating point at rpm/60 in a normal sweep;
    # U w^2 vertical component from axis x: F_z = -i U w^2 (ccw), so by hand
    ex = "  - {kind: unbalance, mass_eccentricity: 0.01, axis: x, speed_rpm: 1500}\n"
    run = sweep(write(tmp_path, platform(ex)), points=40, note=quiet)
    (entry,) = json.loads(run.to_json())["operating"]
    assert entry["speed_rpm"] == 1500.0
    w = 2 * math.pi * 25.0
    z = hand_z(25.0, -1j * 0.01 * w * w)
    assert entry["response"]["Z"]["amplitude"] == pytest.approx(abs(z), rel=1e-10)
    assert entry["response"]["Z"]["phase_deg"] == pytest.approx(
        math.degrees(np.angle(z)), abs=1e-8
    )


def test_operating_run_refuses_a_picture(tmp_path):
    run = sweep(write(tmp_path, platform()), force="Fz", at_hz=[10.0], note=quiet)
    with pytest.raises(EliVibError, match="--plot draws a sweep over a range"):
        run.plot(tmp_path / "x.png")


def test_plain_table_is_what_rich_draws(tmp_path):
    # off a terminal the table is laid out without rich (report.plain); it
    # must be rich's own layout, character for character
    from eli_vib.report import operating as writer
    from eli_vib.report.common import render
    from eli_vib.report.plain import draw

    ex = "  - {kind: unbalance, mass_eccentricity: 0.01, axis: x, speed_rpm: [600, 1800]}\n"
    f = write(tmp_path, platform(ex))
    run = sweep(f, at_rpm=[600, 1500], note=quiet)
    text = run.to_table(color=False)
    assert "Response at 2 operating frequencies" in text
    # the unbalance is one entry of the excitation line
    assert "excitation: unbalance about +x (ccw) at the CM: 0.01 kg·m\n" in text
    n = len(run.result.frequency_hz)
    parts = [
        writer.Unwrapped("excitation: " + writer.drives_text(run.result.drives)),
        "harmonic convention: x(t) = Re(X exp(i ω t)); a phase is a lead over the "
        "excitation",
        *writer.operating_parts(run.result, f"Response at {n} operating frequencies"),
    ]
    rich = render(lambda c: draw(c, "table", f, parts), color=False)
    assert text == rich


def test_the_command_line_list(tmp_path):
    # the CLI passes --at-hz as written: "25,50" is [25, 50]
    f = write(tmp_path, platform())
    a = sweep(f, force="Fz", at_hz="25,50", note=quiet).result
    b = sweep(f, force="Fz", at_hz=[25.0, 50.0], note=quiet).result
    np.testing.assert_array_equal(a.frequency_hz, [25.0, 50.0])
    np.testing.assert_array_equal(a.response, b.response)


SKID = """\
name: skid
body:
  mass: 2400.0
  inertia: {xx: 820.0, yy: 1540.0, zz: 1790.0, xy: -65.0, xz: 110.0, yz: 24.0}
supports:
  - {name: a, position: [0.95, 0.60, -0.45], stiffness: {x: 3.5e5, y: 3.1e5, z: 1.4e6},
     damping: {x: 800, y: 0, z: 2500}, orientation: [0, -30, 0]}
  - {name: b, position: [0.95, -0.60, -0.45], stiffness: {x: 3.5e5, y: 3.1e5, z: 1.4e6},
     orientation: [0, -30, 0]}
  - {name: c, position: [-1.10, 0.55, -0.50], stiffness: {x: 3.0e5, y: 2.8e5, z: 1.2e6},
     damping: {x: 700, y: 650, z: 2200}, orientation: [0, 30, 0]}
  - {name: d, position: [-1.10, -0.55, -0.50], stiffness: {x: 3.0e5, y: 2.8e5, z: 1.2e6},
     orientation: [0, 30, 0]}
points:
  shaft: [0.7, 0.2, 0.35]
"""


@pytest.mark.parametrize(
    ("damping", "excitation"),
    [
        ("damping: {ratio: [0.01, 0.02, 0.03, 0.02, 0.05, 0.01]}\n", "--base"),
        ("damping: {loss_factor: 0.08}\n", "--base"),
        ("damping: {ratio: 0.02}\n", "--force"),
        ("", "unbalance"),
    ],
)
def test_operating_equals_the_sweeps_model(tmp_path, damping, excitation):
    # the operating point is a direct 6x6 solve per frequency; the sweep uses
    # the modal response model (state space for non-classical damping, the
    # load stiffness of the weight kept off the floor's path): the two agree
    # to round-off (1e-9 relative: conditioning of the 6x6 solves near modes)
    text = SKID + damping
    kw = {}
    if excitation == "--base":
        kw = {"base": "Z", "base_input": "acceleration", "amplitude": 0.1}
    elif excitation == "--force":
        kw = {"force": "Fy", "at": "shaft", "amplitude": 300.0}
    else:
        text += (
            "excitations:\n  - {kind: unbalance, mass_eccentricity: 0.01, axis: x, "
            "at: shaft, phase: 20}\n"
        )
    f = write(tmp_path, text)
    full = sweep(
        f, f_from_hz=0.25, f_to_hz=20.0, points=80, log=False, note=quiet, **kw
    )
    at = [2.0, 3.25, 4.5, 7.25, 12.5]
    rows = [int(np.flatnonzero(full.result.frequency_hz == v)[0]) for v in at]
    one = sweep(f, at_hz=at, note=quiet, **kw)
    np.testing.assert_allclose(
        one.result.response, full.result.response[rows], rtol=1e-9, atol=0
    )
    got = one.result.supports["a"]["force"]
    np.testing.assert_allclose(got, full.result.supports["a"]["force"][rows], rtol=1e-9)


def test_undamped_goes_through_the_modal_model(tmp_path):
    # no damping at all: the response is unbounded at a natural frequency,
    # and the operating point gives what the sweep's modal model gives there
    # (its exact inf where the frequency hits the mode's), with the warning
    from eli_vib.analysis.modal import analyse
    from eli_vib.api._modal import load

    text = platform().replace(f", damping: {{x: 300, y: 450, z: {CZ}}}", "")
    f = write(tmp_path, text)
    notes = []
    run = sweep(f, force="Fz", at_hz=[F_N, 2 * F_N], note=notes.append)
    assert any("no damping given" in n for n in notes)
    design = load(f, note=quiet)
    model = analyse(design.system, design.damping).response_model
    w = 2 * np.pi * np.array([F_N, 2 * F_N])
    load_z = np.array([0, 0, 1.0, 0, 0, 0], dtype=complex)
    np.testing.assert_array_equal(run.result.response, model.response(w, load_z))
    # away from it, the one DOF by hand
    assert abs(run.result.response[1, 2]) == pytest.approx(
        1 / abs(K - MASS * w[1] ** 2), rel=1e-10
    )


def test_an_operating_point_loads_none_of_the_sweep_machinery(tmp_path):
    # the cost target (modal + 5 %) holds because nothing of the sweep, the
    # modal response model, scipy or rich is loaded on this path
    import subprocess
    import sys

    f = write(tmp_path, platform())
    code = (
        "import sys\n"
        "from eli_vib.api._operating import operating\n"
        f"out = operating({f!r}, force='Fz', at_hz='25').to_table(color=False)\n"
        "assert 'Response at 1 operating frequency' in out\n"
        "bad = ('eli_vib.analysis.sweep', 'eli_vib.physics.peaks', "
        "'eli_vib.physics.frf', 'eli_vib.report.sweep', 'eli_vib.design.runs', "
        "'scipy', 'rich')\n"
        "print(sorted(m for m in sys.modules if m.startswith(bad)))\n"
    )
    env = {"ELI_VIB_CACHE_DIR": str(tmp_path / "cache")}
    import os

    done = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={**os.environ, **env},
        check=True,
    )
    assert done.stdout.strip() == "[]"


def test_api_operating_takes_what_the_command_line_passes(tmp_path):
    from eli_vib.api._operating import operating

    f = write(tmp_path, platform())
    flags = {"log": True, "supports": False, "max_output": None, "fmt": "table"}
    run = operating(f, force="Fz", at_hz="25", note=quiet, **flags)
    assert run.result.frequency_hz.tolist() == [25.0]
    with pytest.raises(EliVibError, match="drop --from/--to/--points"):
        operating(f, force="Fz", at_hz="25", f_from_hz=1.0, note=quiet)
    with pytest.raises(EliVibError, match="give --at-hz or --at-rpm"):
        operating(f, force="Fz", note=quiet)


def test_at_rpm_repeated_on_the_command_line_takes_every_value(tmp_path, capsys):
    # `--at-rpm 1500 --at-rpm 3000` as `--at-rpm 1500,3000` (not the last only)
    from eli_vib.cli import main

    f = write(tmp_path, platform())
    both = ["sweep", f, "--force", "Fz", "--format", "json"]
    assert main([*both, "--at-rpm", "1500", "--at-rpm", "3000"]) == 0
    repeated = json.loads(capsys.readouterr().out)["operating"]
    assert main([*both, "--at-rpm", "1500,3000"]) == 0
    assert repeated == json.loads(capsys.readouterr().out)["operating"]
    assert [e["speed_rpm"] for e in repeated] == [1500.0, 3000.0]
    assert main([*both, "--at-hz", ""]) == 2  # an empty value is still refused
    assert "--at-hz : not a number: ''" in capsys.readouterr().err
