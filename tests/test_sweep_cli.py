"""``eli-vib sweep`` through the command line: contract, physics, files, errors.

Every test calls ``eli_vib.cli.main`` in-process (as tests/test_cli.py does)
and reads what a user would read: the exit code, stdout (JSON, CSV, table)
and stderr. The physics is checked against independent formulas: the
closed forms of the symmetric platform (``closed_form.symmetric_forced``)
and the one-DOF base-excitation transmissibility.
"""

# Expected messages are kept as whole strings, so that they can be grepped
# for in the source: long lines are allowed here.

from __future__ import annotations

import csv
import io
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli as run

from eli_vib.physics.closed_form import symmetric_forced, symmetric_modal

ELI = Path(__file__).resolve().parent.parent / "configs" / "eli-np-platform.yaml"
DOFS = ("X", "Y", "Z", "phi_x", "phi_y", "phi_z")

# A small symmetric platform of the paper's layout (Y-phi_x and X-phi_y
# coupled because h != 0; Z and phi_z decoupled).
MASS = 1000.0
RADII = (0.8, 1.1, 1.3)
A, B, H = 1.2, 0.7, 0.4
KX, KY, KZ = 2.0e5, 3.0e5, 5.0e5
PUMP = (0.5, -0.3, 0.2)
JX, JY, JZ = (MASS * r**2 for r in RADII)
F_Z = math.sqrt(4 * KZ / MASS) / (2 * math.pi)  # bounce mode [Hz]


def platform_text(*, damping: str = "", extra: str = "", points: bool = True) -> str:
    """YAML of the small symmetric platform; ``damping`` is per support."""
    text = (
        "name: small symmetric\n"
        "body:\n"
        f"  mass: {MASS}\n"
        f"  radii_of_gyration: {{x: {RADII[0]}, y: {RADII[1]}, z: {RADII[2]}}}\n"
        "supports:\n"
        "  symmetric:\n"
        f"    a: {A}\n"
        f"    b: {B}\n"
        f"    h: {H}\n"
        f"    stiffness: {{x: {KX}, y: {KY}, z: {KZ}}}\n"
    )
    if damping:
        text += f"    damping: {damping}\n"
    if points:
        text += "points:\n  pump: [0.5, -0.3, 0.2]\n"
    return text + extra


def write(tmp_path: Path, text: str, name: str = "p.yaml") -> Path:
    f = tmp_path / name
    f.write_text(text)
    return f


def _no_nan(token: str):
    raise AssertionError(f"non-strict JSON literal {token} in the output")


def sweep_json(args, capsys, *, expect_err: str | None = ""):
    """Run ``sweep ... --format json``; return (document, stderr)."""
    code, out, err = run(["sweep", *args, "--format", "json"], capsys)
    assert code == 0, err
    if expect_err is not None:
        assert err == expect_err
    return json.loads(out, parse_constant=_no_nan), err


def arr(values) -> np.ndarray:
    """JSON list -> float array ("inf" -> inf, null -> nan)."""
    return np.array(
        [
            np.inf
            if v == "inf"
            else (-np.inf if v == "-inf" else (np.nan if v is None else v))
            for v in values
        ],
        dtype=float,
    )


def cplx(doc: dict, dof: str, key: str = "response") -> np.ndarray:
    """Complex response of one DOF from amplitude and phase."""
    amp = arr(doc[key][dof]["amplitude"])
    ph = arr(doc[key][dof]["phase_deg"])
    out = np.full(amp.shape, complex(np.inf, 0.0))
    ok = np.isfinite(amp)
    out[ok] = amp[ok] * np.exp(1j * np.radians(ph[ok]))
    return out


UNDAMPED_WARNING = (
    "warning: no damping given: the response at a natural frequency is "
    "unbounded and reported as inf\n"
)


# --- JSON contract ----------------------------------------------------------


def check_contract(doc: dict, point_names: set[str]) -> None:
    for key in (
        "excitation",
        "frequency_hz",
        "response",
        "points",
        "peaks",
        "natural_frequency_hz",
        "warnings",
    ):
        assert key in doc, key
    n = len(doc["frequency_hz"])
    f = np.array(doc["frequency_hz"], dtype=float)
    assert n >= 2 and np.all(np.diff(f) > 0)
    assert set(doc["response"]) == set(DOFS)
    for dof in DOFS:
        assert set(doc["response"][dof]) >= {"amplitude", "phase_deg"}
        assert len(doc["response"][dof]["amplitude"]) == n
        assert len(doc["response"][dof]["phase_deg"]) == n
    assert set(doc["points"]) == point_names
    for entry in doc["points"].values():
        for q in ("displacement", "velocity", "acceleration"):
            assert set(entry[q]) == {"x", "y", "z"}
            for axis in "xyz":
                assert len(entry[q][axis]) == n
    assert len(doc["natural_frequency_hz"]) == 6
    for p in doc["peaks"]:
        assert {"frequency_hz", "dof", "amplitude", "mode"} <= set(p)
        assert p["dof"] in DOFS
        assert p["mode"] in range(1, 7)
    assert isinstance(doc["warnings"], list)


def test_json_contract_on_eli_np_config(capsys):
    doc, _ = sweep_json([ELI, "--force", "Fz", "--at", "laser_head"], capsys)
    check_contract(doc, {"laser_head", "gamma_source", "operator_floor"})
    ex = doc["excitation"]
    assert ex["kind"] == "force" and ex["direction"] == "Fz"
    assert ex["amplitude"] == 1.0 and ex["phase_deg"] == 0.0
    assert ex["point"] == [12.0, -6.0, 4.5] and ex["label"] == "Fz at laser_head"
    assert ex["damped"] is True and doc["warnings"] == []
    # default grid: 1000 log points from 0.1 to 100 Hz plus the six modes
    f = doc["frequency_hz"]
    assert f[0] == 0.1 and f[-1] == 100.0 and len(f) == 1006
    # a force excitation: no transmissibility anywhere
    assert "transmissibility" not in doc
    assert all("transmissibility" not in e for e in doc["points"].values())
    # the config is damped: every amplitude finite, peaks finite and amplified
    for dof in DOFS:
        assert np.all(np.isfinite(arr(doc["response"][dof]["amplitude"])))
    assert doc["peaks"]
    for p in doc["peaks"]:
        assert isinstance(p["amplitude"], float) and p["amplitude"] > 0


def test_json_contract_small_platform_and_point_kinematics(tmp_path, capsys):
    f = write(tmp_path, platform_text(damping="{x: 300, y: 300, z: 900}"))
    doc, _ = sweep_json([f, "--torque", "Mx", "--points", "60"], capsys)
    check_contract(doc, {"pump"})
    assert doc["excitation"]["direction"] == "Mx" and "point" not in doc["excitation"]
    w = 2 * np.pi * np.array(doc["frequency_hz"])
    pump = doc["points"]["pump"]
    for axis in "xyz":
        d = arr(pump["displacement"][axis])
        # velocity = w u, acceleration = w^2 u: one multiplication each, so
        # equal to a few ulp; 1e-12 covers the amplitude/phase round trip.
        np.testing.assert_allclose(
            arr(pump["velocity"][axis]), w * d, rtol=1e-12, atol=0
        )
        np.testing.assert_allclose(
            arr(pump["acceleration"][axis]), w**2 * d, rtol=1e-12, atol=0
        )
    # u = [X, Y, Z] + phi x r: for Mx only Y and phi_x move, so
    # u_y = Y - phi_x r_z and u_z = phi_x r_y (complex sum, tolerance as above
    # plus the cancellation of two terms of similar size: 1e-9).
    y, px = cplx(doc, "Y"), cplx(doc, "phi_x")
    np.testing.assert_allclose(
        arr(pump["displacement"]["y"]), np.abs(y - px * PUMP[2]), rtol=1e-9, atol=0
    )
    np.testing.assert_allclose(
        arr(pump["displacement"]["z"]), np.abs(px * PUMP[1]), rtol=1e-9, atol=0
    )
    assert np.all(arr(pump["displacement"]["x"]) == 0)


def test_table_format_and_no_file_uses_example(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["sweep", "--base", "Z", "--points", "50"], capsys)
    assert code == 0
    assert err == (
        "no platform file given and no eli-vib.yaml here: using the built-in "
        "example platform ('eli-vib example' prints it)\n"
    )
    assert "Resonance peaks" in out and "built-in example" in out
    write(tmp_path, platform_text(), "eli-vib.yaml")
    doc, err = sweep_json(["--force", "Fz", "--points", "20"], capsys, expect_err=None)
    assert err == "using eli-vib.yaml from the current directory\n" + UNDAMPED_WARNING
    assert doc["source"] == "eli-vib.yaml"


# --- closed form vs CLI -----------------------------------------------------

CASES = {
    "Mx": ("--torque", ("Y", "phi_x"), ("p3", "p4")),
    "My": ("--torque", ("X", "phi_y"), ("p1", "p2")),
    "Mz": ("--torque", ("phi_z",), ("p6",)),
    "Fz": ("--force", ("Z",), ("p5",)),
}


@pytest.mark.parametrize("load", list(CASES))
def test_undamped_symmetric_matches_closed_form(load, tmp_path, capsys):
    flag, excited, poles = CASES[load]
    # the paper's forced closed forms leave the weight out
    f = write(tmp_path, platform_text(extra="gravity_stiffness: false\n"))
    amp = 3.5
    doc, _ = sweep_json(
        [
            f,
            flag,
            load,
            "--amplitude",
            amp,
            "--points",
            "300",
            "--from",
            "0.2",
            "--to",
            "40",
        ],
        capsys,
        expect_err=UNDAMPED_WARNING,
    )
    freq = np.array(doc["frequency_hz"])
    nat = np.array(doc["natural_frequency_hz"])
    ref = symmetric_forced(
        load, 2 * np.pi * freq, MASS, JX, JY, JZ, A, B, H, KX, KY, KZ, amplitude=amp
    )
    # Away from resonance: more than 1e-4 relative from every natural
    # frequency, the condition number of (K - w^2 M) is below ~1e4, so
    # round-off of both computations stays far below 1e-9.
    away = np.min(np.abs(freq[:, None] / nat[None, :] - 1), axis=1) > 1e-4
    assert away.sum() >= 290
    largest = 0.0
    for dof in excited:
        got = arr(doc["response"][dof]["amplitude"])
        np.testing.assert_allclose(got[away], np.abs(ref[dof][away]), rtol=1e-9, atol=0)
        largest = max(largest, float(np.max(got[away])))
    for dof in set(DOFS) - set(excited):
        got = arr(doc["response"][dof]["amplitude"])
        # DOF the closed form leaves at rest: nothing beyond eigenvector
        # round-off (1e-12 of the excited amplitudes).
        assert np.all(got <= 1e-12 * largest), dof
    # Undamped: the excited DOF are "inf" exactly at the closed-form poles.
    modal = symmetric_modal(MASS, JX, JY, JZ, A, B, H, KX, KY, KZ)
    pole_hz = sorted(modal[p] / (2 * math.pi) for p in poles)
    for dof in excited:
        raw = doc["response"][dof]["amplitude"]
        inf_at = sorted(fr for fr, v in zip(freq, raw, strict=True) if v == "inf")
        # the grid holds the numeric natural frequencies; they equal the
        # closed-form ones to 1e-9 (tests/test_closed_form.py)
        assert inf_at == pytest.approx(pole_hz, rel=1e-9)
        phases = doc["response"][dof]["phase_deg"]
        assert all(
            (p is None) == (v == "inf") for v, p in zip(raw, phases, strict=True)
        )
    # the undamped peaks are exactly those poles, reported as "inf"
    peaks = [p for p in doc["peaks"] if p["dof"] in excited]
    assert {p["frequency_hz"] for p in peaks} == set(inf_at)
    assert all(p["amplitude"] == "inf" for p in peaks)
    assert len(peaks) == len(excited) * len(poles)


def test_undamped_grid_has_modes_and_no_nan(tmp_path, capsys):
    f = write(tmp_path, platform_text())
    doc, _ = sweep_json(
        [f, "--force", "Fz", "--at", "pump", "--points", "40"],
        capsys,
        expect_err=UNDAMPED_WARNING,
    )
    assert doc["warnings"] == [UNDAMPED_WARNING.removeprefix("warning: ").strip()]
    assert doc["excitation"]["damped"] is False
    freq = doc["frequency_hz"]
    for fn in doc["natural_frequency_hz"]:
        assert fn in freq  # inserted exactly, not approximately
    # Fz at the pump excites Z, (Y, phi_x) and (X, phi_y): all but phi_z
    for dof in DOFS:
        raw = doc["response"][dof]["amplitude"]
        assert None not in raw
        assert all(
            v == "inf" or (isinstance(v, float) and math.isfinite(v)) for v in raw
        )
    for entry in doc["points"].values():
        for q in ("displacement", "velocity", "acceleration"):
            for axis in "xyz":
                assert None not in entry[q][axis]
    i = freq.index(min(doc["natural_frequency_hz"], key=lambda x: abs(x - F_Z)))
    assert doc["response"]["Z"]["amplitude"][i] == "inf"


def test_linear_grid_from_zero(tmp_path, capsys):
    f = write(tmp_path, platform_text(damping="{x: 300, y: 300, z: 900}"))
    doc, _ = sweep_json(
        [f, "--force", "Fz", "--linear", "--from", "0", "--to", "20", "--points", "21"],
        capsys,
    )
    freq = np.array(doc["frequency_hz"])
    nat = [fn for fn in doc["natural_frequency_hz"] if fn <= 20]
    assert len(freq) == 21 + len(nat)
    grid = np.setdiff1d(freq, nat)
    np.testing.assert_array_equal(grid, np.linspace(0, 20, 21))
    # at 0 Hz the static deflection F / (4 k_z) (exact to round-off)
    assert doc["response"]["Z"]["amplitude"][0] == pytest.approx(
        1 / (4 * KZ), rel=1e-12
    )


# --- ground motion ----------------------------------------------------------


def one_dof_transmissibility(r, zeta):
    return np.sqrt((1 + (2 * zeta * r) ** 2) / ((1 - r**2) ** 2 + (2 * zeta * r) ** 2))


@pytest.mark.parametrize("cz", [500.0, 2000.0, 8000.0])
def test_ground_z_one_dof_transmissibility(cz, tmp_path, capsys):
    # Z is decoupled on the symmetric layout: a one-DOF system of mass m,
    # stiffness 4 k_z and damping 4 c_z.
    f = write(tmp_path, platform_text(damping=f"{{x: 100, y: 100, z: {cz}}}"))
    doc, _ = sweep_json(
        [f, "--base", "Z", "--from", "0.5", "--to", "50", "--points", "300"], capsys
    )
    zeta = 4 * cz / (2 * math.sqrt(4 * KZ * MASS))
    freq = np.array(doc["frequency_hz"])
    expected = one_dof_transmissibility(freq / F_Z, zeta)
    # closed-form amplitude of a 2x2-free one-DOF problem: round-off only
    np.testing.assert_allclose(
        arr(doc["transmissibility"]["Z"]["amplitude"]), expected, rtol=1e-9, atol=0
    )
    # unit floor displacement: the response is the transmissibility
    np.testing.assert_allclose(
        arr(doc["response"]["Z"]["amplitude"]), expected, rtol=1e-9, atol=0
    )
    # no other DOF moves (round-off of the modal sums only)
    for dof in set(DOFS) - {"Z"}:
        assert np.all(arr(doc["transmissibility"][dof]["amplitude"]) <= 1e-12)
    # a point moves with Z only: its z transmissibility is the same curve
    np.testing.assert_allclose(
        arr(doc["points"]["pump"]["transmissibility"]["z"]), expected, rtol=1e-9, atol=0
    )
    ex = doc["excitation"]
    assert (ex["kind"], ex["direction"], ex["base_input"]) == (
        "base",
        "Z",
        "displacement",
    )
    # the single peak: at f_n sqrt(sqrt(1 + 8 zeta^2) - 1) / (2 zeta); the
    # product refines peaks to 1e-6 relative (the contract)
    f_peak = F_Z * math.sqrt(math.sqrt(1 + 8 * zeta**2) - 1) / (2 * zeta)
    peaks = [p for p in doc["peaks"] if p["dof"] == "Z"]
    assert len(peaks) == 1
    assert peaks[0]["frequency_hz"] == pytest.approx(f_peak, rel=1e-6)
    # |T| is flat at its top: a 1e-6 error in f costs ~1e-12 in amplitude
    assert peaks[0]["amplitude"] == pytest.approx(
        float(one_dof_transmissibility(f_peak / F_Z, zeta)), rel=1e-9
    )


@pytest.mark.parametrize(
    "kind,power,shift", [("velocity", 1, -90.0), ("acceleration", 2, 180.0)]
)
def test_base_input_velocity_and_acceleration(kind, power, shift, tmp_path, capsys):
    f = write(tmp_path, platform_text(damping="{x: 300, y: 300, z: 900}"))
    args = [f, "--base", "X", "--points", "80", "--from", "0.5", "--to", "30"]
    disp, _ = sweep_json(args, capsys)
    amp = 0.02
    other, _ = sweep_json([*args, "--base-input", kind, "--amplitude", amp], capsys)
    assert other["excitation"]["base_input"] == kind
    assert other["frequency_hz"] == disp["frequency_hz"]
    w = 2 * np.pi * np.array(disp["frequency_hz"])
    for dof in ("X", "phi_y"):
        # displacement = input / (i w) resp. input / (-w^2): one division,
        # so equal to round-off (1e-12)
        np.testing.assert_allclose(
            arr(other["response"][dof]["amplitude"]),
            amp / w**power * arr(disp["response"][dof]["amplitude"]),
            rtol=1e-12,
            atol=0,
        )
        # the phase moves by -90 deg (1/i) resp. 180 deg (-1/w^2); compared
        # as unit phasors, 1e-9 absolute on numbers of size 1
        np.testing.assert_allclose(
            np.exp(1j * np.radians(arr(other["response"][dof]["phase_deg"]))),
            np.exp(1j * np.radians(arr(disp["response"][dof]["phase_deg"]) + shift)),
            rtol=0,
            atol=1e-9,
        )
        # transmissibility is over the floor *displacement*: unchanged
        np.testing.assert_allclose(
            arr(other["transmissibility"][dof]["amplitude"]),
            arr(disp["transmissibility"][dof]["amplitude"]),
            rtol=1e-12,
            atol=0,
        )


def test_transmissibility_only_for_a_single_floor_excitation(tmp_path, capsys):
    two = (
        "excitations:\n"
        "  - {kind: base, direction: Z}\n"
        "  - {kind: base, direction: X, base_input: velocity, amplitude: 0.001}\n"
    )
    mixed = "excitations:\n  - {kind: base, direction: Z}\n  - {kind: force, direction: z}\n"
    single = (
        "excitations:\n  - {kind: base, direction: Z, amplitude: 0.003, phase: 30}\n"
    )
    damping = "{x: 300, y: 300, z: 900}"
    for extra, present in ((two, False), (mixed, False), (single, True)):
        f = write(tmp_path, platform_text(damping=damping, extra=extra))
        doc, _ = sweep_json([f, "--points", "30"], capsys)
        assert ("transmissibility" in doc) is present
        assert ("transmissibility" in doc["points"]["pump"]) is present
    # the single file excitation equals --base Z: transmissibility does not
    # depend on the amplitude or phase of the floor motion (1e-12: round-off)
    flag, _ = sweep_json(
        [
            write(tmp_path, platform_text(damping=damping), "q.yaml"),
            "--base",
            "Z",
            "--points",
            "30",
        ],
        capsys,
    )
    np.testing.assert_allclose(
        cplx(doc, "Z", "transmissibility"),
        cplx(flag, "Z", "transmissibility"),
        rtol=1e-12,
        atol=0,
    )


def test_command_line_excitation_replaces_the_files(tmp_path, capsys):
    extra = "excitations:\n  - {kind: force, direction: z}\n"
    f = write(tmp_path, platform_text(damping="{x: 300, y: 300, z: 900}", extra=extra))
    doc, err = sweep_json([f, "--base", "Z", "--points", "20"], capsys, expect_err=None)
    assert err == "note: the command-line excitation replaces the file's excitations:\n"
    assert [d["kind"] for d in doc["excitation"]["drives"]] == ["base"]


# --- force at a point, combined loads, phase --------------------------------


@pytest.mark.parametrize(
    "force,equivalent",
    [
        # r x F with F = F e_z: (y F, -x F, 0)
        (
            "Fz",
            "  - {kind: force, direction: z, amplitude: 2.0}\n"
            "  - {kind: torque, direction: Mx, amplitude: -0.6}\n"
            "  - {kind: torque, direction: My, amplitude: -1.0}\n",
        ),
        # r x F with F = F e_x: (0, z F, -y F)
        (
            "Fx",
            "  - {kind: force, direction: Fx, amplitude: 2.0}\n"
            "  - {kind: torque, direction: y, amplitude: 0.4}\n"
            "  - {kind: torque, direction: z, amplitude: 0.6}\n",
        ),
    ],
)
@pytest.mark.parametrize("damping", ["", "{x: 300, y: 300, z: 900}"])
def test_force_at_point_is_force_plus_moments(
    force, equivalent, damping, tmp_path, capsys
):
    f = write(tmp_path, platform_text(damping=damping))
    g = write(
        tmp_path,
        platform_text(damping=damping, extra="excitations:\n" + equivalent),
        "combined.yaml",
    )
    expect = "" if damping else UNDAMPED_WARNING
    grid = ["--points", "120"]
    named, _ = sweep_json(
        [f, "--force", force, "--at", "pump", "--amplitude", 2, *grid],
        capsys,
        expect_err=expect,
    )
    coords, _ = sweep_json(
        [f, "--force", force, "--at", "0.5,-0.3,0.2", "--amplitude", 2, *grid],
        capsys,
        expect_err=expect,
    )
    combined, _ = sweep_json([g, *grid], capsys, expect_err=expect)
    assert named["excitation"]["label"] == f"{force} at pump"
    assert coords["excitation"]["label"] == f"{force} at [0.5, -0.3, 0.2]"
    assert named["excitation"]["point"] == coords["excitation"]["point"] == list(PUMP)
    assert len(combined["excitation"]["drives"]) == 3
    assert named["response"] == coords["response"]
    for dof in DOFS:
        a, b = (
            named["response"][dof]["amplitude"],
            combined["response"][dof]["amplitude"],
        )
        # the same load vector summed in another order: round-off, 1e-12
        # the same load vector, summed in another order: round-off, so
        # 1e-12 of the largest finite amplitude of that DOF
        assert [v == "inf" for v in a] == [v == "inf" for v in b]
        ok = np.isfinite(arr(a))
        za, zb = cplx(named, dof)[ok], cplx(combined, dof)[ok]
        np.testing.assert_allclose(
            za, zb, rtol=0, atol=1e-12 * float(np.max(np.abs(za)))
        )
    # the moment arm matters: a force at the CM does not rotate the body
    at_cm, _ = sweep_json(
        [f, "--force", force, "--amplitude", 2, *grid], capsys, expect_err=expect
    )
    rot = "phi_x" if force == "Fz" else "phi_z"
    assert max(arr(at_cm["response"][rot]["amplitude"])) == 0
    assert max(arr(named["response"][rot]["amplitude"])) > 0


CANCEL = (
    "excitations:\n"
    "  - {kind: force, direction: z, amplitude: 2.0}\n"
    "  - {kind: force, direction: Fz, amplitude: 2.0, phase: 180}\n"
)


def test_opposite_phases_cancel_damped(tmp_path, capsys):
    damping = "{x: 300, y: 300, z: 900}"
    f = write(tmp_path, platform_text(damping=damping, extra=CANCEL))
    one = write(tmp_path, platform_text(damping=damping), "one.yaml")
    doc, _ = sweep_json([f, "--points", "50"], capsys)
    ref, _ = sweep_json(
        [one, "--force", "Fz", "--amplitude", 2, "--points", "50"], capsys
    )
    assert [d["phase_deg"] for d in doc["excitation"]["drives"]] == [0.0, 180.0]
    scale = max(arr(ref["response"]["Z"]["amplitude"]))
    # exp(i pi) = -1 + 1.2e-16 i in floating point: what is left is round-off
    for dof in DOFS:
        assert np.all(arr(doc["response"][dof]["amplitude"]) <= 1e-15 * scale)
    # phase 90 deg: same amplitude, response phase shifted by 90 deg
    quarter = write(
        tmp_path,
        platform_text(
            damping=damping,
            extra=(
                "excitations:\n  - {kind: force, direction: z, amplitude: 2.0, phase: 90}\n"
            ),
        ),
        "q.yaml",
    )
    q, _ = sweep_json([quarter, "--points", "50"], capsys)
    # unit phasors compared to 1e-9: degrees printed from float angles
    np.testing.assert_allclose(cplx(q, "Z"), 1j * cplx(ref, "Z"), rtol=1e-9, atol=0)


def test_opposite_phases_cancel_undamped(tmp_path, capsys):
    f = write(tmp_path, platform_text(extra=CANCEL))
    doc, _ = sweep_json([f, "--points", "50"], capsys, expect_err=None)
    assert "inf" not in doc["response"]["Z"]["amplitude"]
    assert doc["peaks"] == []


# --- damping ----------------------------------------------------------------


def test_modal_damping_ratio(tmp_path, capsys):
    zeta = 0.05
    f = write(tmp_path, platform_text(extra=f"damping: {{ratio: {zeta}}}\n"))
    doc, _ = sweep_json([f, "--force", "Fz", "--points", "100"], capsys)
    assert doc["excitation"]["damped"] is True and doc["warnings"] == []
    assert np.all(np.isfinite(arr(doc["response"]["Z"]["amplitude"])))
    (peak,) = doc["peaks"]
    assert peak["dof"] == "Z" and peak["mode"] == 4  # bounce is mode 4 here
    assert peak["static_amplitude"] == pytest.approx(1 / (4 * KZ), rel=1e-12)
    # one-DOF receptance: peak at f_n sqrt(1 - 2 zeta^2) (refined to 1e-6),
    # amplification 1 / (2 zeta sqrt(1 - zeta^2)) (flat top: ~1e-12, use 1e-9)
    assert peak["frequency_hz"] == pytest.approx(
        F_Z * math.sqrt(1 - 2 * zeta**2), rel=1e-6
    )
    exact = 1 / (2 * zeta * math.sqrt(1 - zeta**2))
    assert peak["amplification"] == pytest.approx(exact, rel=1e-9)
    # the textbook 1/(2 zeta) is low by the factor 1/sqrt(1 - zeta^2),
    # 1 + zeta^2/2 = 1.00125 at zeta = 0.05: 1.3e-3 covers it and no more
    assert peak["amplification"] == pytest.approx(1 / (2 * zeta), rel=1.3e-3)


def test_modal_damping_ratio_per_mode(tmp_path, capsys):
    # only mode 4 (bounce) damped: Fz sees zeta = 0.05, as above
    f = write(
        tmp_path, platform_text(extra="damping: {ratio: [0, 0, 0, 0.05, 0, 0]}\n")
    )
    doc, err = sweep_json(
        [f, "--force", "Fz", "--points", "100"], capsys, expect_err=None
    )
    # the other elastic modes have no damping at all: said on stderr
    assert err.startswith("warning: no damping acts on modes 1 (X)")
    (peak,) = doc["peaks"]
    assert peak["amplification"] == pytest.approx(
        1 / (2 * 0.05 * math.sqrt(1 - 0.0025)), rel=1e-9
    )


def test_loss_factor(tmp_path, capsys):
    eta = 0.1
    f = write(tmp_path, platform_text(extra=f"damping: {{loss_factor: {eta}}}\n"))
    doc, _ = sweep_json([f, "--torque", "Mx", "--points", "100"], capsys)
    assert doc["excitation"]["damped"] is True and doc["warnings"] == []
    for dof in DOFS:
        assert np.all(np.isfinite(arr(doc["response"][dof]["amplitude"])))
    peaks = doc["peaks"]
    assert {p["dof"] for p in peaks} == {"Y", "phi_x"}
    for p in peaks:
        assert isinstance(p["amplitude"], float) and p["amplification"] > 1
    doc, _ = sweep_json([f, "--force", "Fz", "--points", "100"], capsys)
    (peak,) = doc["peaks"]
    # |1 / (k (1 - r^2 + i eta))| is largest at r = 1 exactly: F / (4 k_z eta);
    # the static reference is K^-1 F = F / (4 k_z) (a loss factor describes
    # harmonic motion only), so the ratio is 1 / eta (flat top, 1e-9 as above)
    assert peak["frequency_hz"] == pytest.approx(F_Z, rel=1e-6)
    assert peak["amplitude"] == pytest.approx(1 / (4 * KZ * eta), rel=1e-9)
    assert peak["amplification"] == pytest.approx(1 / eta, rel=1e-9)


@pytest.mark.parametrize(
    "damping_yaml",
    [
        platform_text(damping="{z: 2000}"),  # support dampers: phi_z gets none
        platform_text(
            extra="damping: {ratio: [0, 0, 0, 0.05, 0, 0]}\n"
        ),  # mode 3 = phi_z none
    ],
)
def test_undamped_mode_of_a_partly_damped_platform_is_warned(
    damping_yaml, tmp_path, capsys
):
    f = write(tmp_path, damping_yaml)
    doc, err = sweep_json(
        [f, "--torque", "Mz", "--points", "50"], capsys, expect_err=None
    )
    assert "inf" in doc["response"]["phi_z"]["amplitude"]
    assert err.startswith("warning: ") and doc["warnings"]


# --- CSV, --output, --plot --------------------------------------------------


def test_csv(tmp_path, capsys):
    f = write(tmp_path, platform_text())
    args = ["sweep", f, "--torque", "My", "--points", "40"]
    code, out, err = run([*args, "--format", "csv"], capsys)
    assert code == 0 and err == UNDAMPED_WARNING
    rows = list(csv.reader(io.StringIO(out)))
    header = ["frequency_hz"]
    for d in DOFS:  # each column's unit in its header (issue 17)
        unit = "rad" if d.startswith("phi") else "m"
        header += [f"{d}_amplitude [{unit}]", f"{d}_phase_deg"]
    for q, unit in (
        ("displacement", "m"),
        ("velocity", "m/s"),
        ("acceleration", "m/s^2"),
    ):
        header += [f"pump_{q}_{a} [{unit}]" for a in "xyz"]
    assert rows[0] == header
    doc, _ = sweep_json(args[1:], capsys, expect_err=None)
    assert len(rows) - 1 == len(doc["frequency_hz"])
    assert all(len(r) == len(header) for r in rows)
    table = {name: [r[i] for r in rows[1:]] for i, name in enumerate(header)}
    # 10 significant digits are written: 5e-10 relative rounding, so 1e-9
    np.testing.assert_allclose(
        [float(v) for v in table["frequency_hz"]],
        doc["frequency_hz"],
        rtol=1e-9,
        atol=0,
    )
    for d in DOFS:
        raw = doc["response"][d]["amplitude"]
        column = table[f"{d}_amplitude [{'rad' if d.startswith('phi') else 'm'}]"]
        assert [v == "inf" for v in column] == [v == "inf" for v in raw]
        np.testing.assert_allclose(
            [float(v) for v in column], arr(raw), rtol=1e-9, atol=0
        )
        # an unbounded amplitude has no phase: an empty cell, else a number
        for v, p in zip(raw, table[f"{d}_phase_deg"], strict=True):
            assert (p == "") == (v == "inf")


def test_output_is_atomic(tmp_path, capsys):
    f = write(tmp_path, platform_text(damping="{x: 300, y: 300, z: 900}"))
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    for fmt, name in (("json", "s.json"), ("csv", "s.csv"), ("table", "s.txt")):
        target = out_dir / name
        code, out, err = run(
            [
                "sweep",
                f,
                "--base",
                "Z",
                "--points",
                "30",
                "--format",
                fmt,
                "--output",
                target,
            ],
            capsys,
        )
        assert code == 0 and out == "" and err == ""
        assert target.stat().st_size > 0
    assert sorted(p.name for p in out_dir.iterdir()) == ["s.csv", "s.json", "s.txt"]
    assert json.loads((out_dir / "s.json").read_text())["frequency_hz"]
    code, _, err = run(["sweep", f, "--base", "Z", "--output", f], capsys)
    assert (
        code == 2
        and err == f"error: --output {f} is an input file; refusing to overwrite it\n"
    )


def test_plot_png_and_svg(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    f = write(tmp_path, platform_text())
    out_dir = tmp_path / "plots"
    out_dir.mkdir()
    png, svg = out_dir / "out.png", out_dir / "out.svg"
    code, out, err = run(
        [
            "sweep",
            f,
            "--torque",
            "Mx",
            "--points",
            "40",
            "--format",
            "json",
            "--plot",
            png,
        ],
        capsys,
    )
    assert code == 0 and err == UNDAMPED_WARNING
    assert json.loads(out)["frequency_hz"]  # the plot does not replace the report
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, _, _ = run(
        ["sweep", f, "--torque", "Mx", "--points", "40", "--plot", svg], capsys
    )
    assert code == 0 and b"<svg" in svg.read_bytes()[:2000]
    assert sorted(p.name for p in out_dir.iterdir()) == ["out.png", "out.svg"]


def test_plot_file_gets_normal_permissions(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    f = write(tmp_path, platform_text(damping="{x: 300, y: 300, z: 900}"))
    png = tmp_path / "out.png"
    code, _, _ = run(
        ["sweep", f, "--base", "Z", "--points", "20", "--plot", png], capsys
    )
    assert code == 0
    umask = os.umask(0)
    os.umask(umask)
    assert png.stat().st_mode & 0o777 == 0o666 & ~umask


def test_plot_without_matplotlib(tmp_path, capsys, monkeypatch):
    import sys

    for mod in (
        "matplotlib",
        "matplotlib.figure",
        "matplotlib.backends",
        "matplotlib.backends.backend_agg",
    ):
        monkeypatch.setitem(sys.modules, mod, None)  # import raises ImportError
    f = write(tmp_path, platform_text(damping="{x: 300, y: 300, z: 900}"))
    png = tmp_path / "out.png"
    code, out, err = run(
        ["sweep", f, "--base", "Z", "--points", "20", "--plot", png], capsys
    )
    assert code == 2 and out == ""
    assert (
        err
        == "error: plotting needs matplotlib: pip install matplotlib (or, from the eli-vib source folder, pip install '.[plot]')\n"
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.yaml"]  # no temp left


def test_plot_bad_suffix(tmp_path, capsys):
    f = write(tmp_path, platform_text())
    code, out, err = run(
        ["sweep", f, "--torque", "Mx", "--plot", tmp_path / "out.txt"], capsys
    )
    assert code == 2 and out == ""
    assert (
        err
        == f"error: --plot {tmp_path / 'out.txt'}: the file name must end in .png or .svg\n"
    )


def test_plot_into_missing_directory(tmp_path, capsys):
    f = write(tmp_path, platform_text(damping="{x: 300, y: 300, z: 900}"))
    code, _, err = run(
        [
            "sweep",
            f,
            "--base",
            "Z",
            "--points",
            "20",
            "--plot",
            tmp_path / "nowhere" / "out.png",
        ],
        capsys,
    )
    assert code == 2 and err.count("\n") == 1 and err.startswith("error: ")


# --- bad flags ----------------------------------------------------------------

BAD_FLAGS = [
    (
        ["--torque", "Mx", "--force", "Fz"],
        "error: give one of --torque, --force and --base (got --torque and --force)",
    ),
    (
        ["--force", "Fz", "--base", "Z"],
        "error: give one of --torque, --force and --base (got --force and --base)",
    ),
    (["--torque", "Mx", "--at", "pump"], "error: --at goes with --force"),
    (["--at", "pump"], "error: --at goes with --force"),
    (
        ["--force", "Fz", "--at", "nowhere"],
        "error: --at nowhere: not a point name or x,y,z in metres (points: pump)",
    ),
    (
        ["--force", "Fz", "--at", "1,2"],
        "error: --at 1,2: not a point name or x,y,z in metres (points: pump)",
    ),
    (
        ["--force", "Fz", "--at", "nan,0,0"],
        "error: --at nan,0,0: not a point name or x,y,z in metres (points: pump)",
    ),
    (
        ["--torque", "Mx", "--from", "10", "--to", "10"],
        "error: --from and --to are both 10 Hz: for the response at one frequency use --at-hz 10",
    ),
    (
        ["--torque", "Mx", "--from", "20", "--to", "10"],
        "error: need 0 <= --from < --to (got 20 and 10)",
    ),
    (
        ["--torque", "Mx", "--from", "-1", "--linear"],
        "error: need 0 <= --from < --to (got -1 and 100)",
    ),
    (
        ["--torque", "Mx", "--from", "0"],
        "error: a --log grid needs --from > 0 (or use --linear)",
    ),
    (
        ["--torque", "Mx", "--points", "1"],
        "error: --points must be from 2: for the response at given frequencies use --at-hz F1,F2 (or --at-rpm)",
    ),
    (
        ["--torque", "Mx", "--points", "200001"],
        "error: --points must be from 2 to 200000 (got 200001)",
    ),
    (
        ["--torque", "Mx", "--amplitude", "nan"],
        "error: --amplitude must be a finite number (got nan)",
    ),
    (
        ["--torque", "Mx", "--amplitude", "inf"],
        "error: --amplitude must be a finite number (got inf)",
    ),
    (
        ["--torque", "Mx", "--base-input", "velocity"],
        "error: --base-input goes with --base",
    ),
    (
        [],
        "error: no excitation: give --torque, --force or --base, or list 'excitations:' "
        "in the platform file",
    ),
]


@pytest.mark.parametrize(
    "args,message", BAD_FLAGS, ids=[" ".join(a) or "none" for a, _ in BAD_FLAGS]
)
def test_bad_flags(args, message, tmp_path, capsys):
    f = write(tmp_path, platform_text())
    code, out, err = run(["sweep", f, *args], capsys)
    assert code == 2 and out == ""
    assert err == message + "\n"
    assert "Traceback" not in err


def test_at_unknown_point_without_points(tmp_path, capsys):
    f = write(tmp_path, platform_text(points=False))
    code, _, err = run(["sweep", f, "--force", "Fz", "--at", "pump"], capsys)
    assert code == 2
    assert (
        err
        == "error: --at pump: not a point name or x,y,z in metres (points: none defined)\n"
    )


def test_no_excitation_with_the_builtin_example(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["sweep"], capsys)
    assert code == 2 and out == ""
    # the notice about the example comes first (the contract: "said on
    # stderr"), then the one error line
    assert err.splitlines() == [
        "no platform file given and no eli-vib.yaml here: using the built-in "
        "example platform ('eli-vib example' prints it)",
        "error: no excitation: give --torque, --force or --base, or list "
        "'excitations:' in the platform file",
    ]


def test_bad_choice_is_click_usage_error(tmp_path, capsys):
    f = write(tmp_path, platform_text())
    code, _, err = run(["sweep", f, "--torque", "Fz"], capsys)
    assert code == 2 and "'Fz' is not one of 'Mx', 'My', 'Mz'" in err
    assert "Traceback" not in err


# --- bad excitation blocks ----------------------------------------------------

# The platform text has 12 lines; "excitations:" is line 13, item 0 line 14.
BAD_EXCITATIONS = [
    (
        "  - kind: pull\n    direction: z\n",
        "14:11: excitations[0].kind: must be one of 'force', 'torque', 'base' or 'unbalance' (got 'pull')",
    ),
    (
        "  - kind: force\n    direction: w\n",
        "14:5: excitations[0]: a force direction must be x, y or z (or Fx, Fy, Fz) (got 'w')",
    ),
    (
        "  - kind: force\n    direction: Mz\n",
        "14:5: excitations[0]: a force direction must be x, y or z (or Fx, Fy, Fz) (got 'Mz')",
    ),
    (
        "  - kind: torque\n    direction: Fx\n",
        "14:5: excitations[0]: a torque direction must be x, y or z (or Mx, My, Mz) (got 'Fx')",
    ),
    (
        "  - kind: base\n    direction: x\n",
        "14:5: excitations[0]: a base motion direction must be one of X, Y, Z, phi_x, phi_y, "
        "phi_z (got 'x')",
    ),
    (
        "  - kind: force\n    direction: z\n    point: nowhere\n",
        "16:12: excitations[0].point: unknown point 'nowhere' (points: pump)",
    ),
    (
        "  - {kind: force, direction: z}\n  - {kind: force, direction: z, point: nowhere}\n",
        "15:40: excitations[1].point: unknown point 'nowhere' (points: pump)",
    ),
    (
        "  - kind: force\n    direction: z\n  - kind: torque\n    direction: x\n    point: pump\n",
        "16:5: excitations[1]: a torque on a rigid body acts the same wherever it is applied: "
        "remove 'point'",
    ),
    (
        "  - kind: base\n    direction: Z\n    point: pump\n",
        "14:5: excitations[0]: a base motion moves the whole floor: remove 'point'",
    ),
    (
        "  - kind: force\n    direction: z\n    amplitde: 2\n",
        "16:5: excitations[0]: unknown key 'amplitde' (did you mean 'amplitude'?)",
    ),
    (
        "  - kind: base\n    direction: Z\n    base_inptu: velocity\n",
        "16:5: excitations[0]: unknown key 'base_inptu' (did you mean 'base_input'?)",
    ),
    (
        "  - kind: base\n    direction: Z\n    base_input: jerk\n",
        "16:17: excitations[0].base_input: must be one of 'displacement', 'velocity' or "
        "'acceleration' (got 'jerk')",
    ),
    (
        "  - kind: force\n    direction: z\n    amplitude: .nan\n",
        "16:16: excitations[0].amplitude: must be a finite number (got .nan)",
    ),
    ("  - kind: force\n", "14:5: excitations[0].direction: required key missing"),
]


@pytest.mark.parametrize(
    "block,line", BAD_EXCITATIONS, ids=[f"case{i}" for i in range(len(BAD_EXCITATIONS))]
)
def test_bad_excitation_block(block, line, tmp_path, capsys):
    text = platform_text(extra="excitations:\n" + block)
    assert text.splitlines()[12] == "excitations:"  # the line numbers above
    f = write(tmp_path, text)
    code, out, err = run(["sweep", f], capsys)
    assert code == 2 and out == ""
    assert err == f"{f}:{line}\n"


def test_bad_point_list_is_one_line(tmp_path, capsys):
    f = write(
        tmp_path,
        platform_text(
            extra="excitations:\n  - kind: force\n    direction: z\n    point: [1, 2]\n"
        ),
    )
    code, _, err = run(["sweep", f], capsys)
    assert code == 2
    assert err.count("\n") == 1
    assert err.startswith(f"{f}:16:12: excitations[0].point: ")


def test_supports_in_the_json_only_when_asked(capsys):
    from conftest import run_cli as _run

    cfg = Path(__file__).resolve().parent.parent / "configs" / "machine-on-mounts.yaml"
    args = ["sweep", cfg, "--force", "Fz", "--points", "50", "--format", "json"]
    code, out, _ = _run(args, capsys)
    assert code == 0 and "supports" not in json.loads(out)
    code, out, _ = _run([*args, "--supports"], capsys)
    doc = json.loads(out)
    assert code == 0
    assert set(doc["supports"]["front-left"]) == {"deformation", "force"}
    assert set(doc["supports"]["front-left"]["force"]["z"]) == {
        "amplitude",
        "phase_deg",
    }
    assert list(doc["response"]) == ["X", "Y", "Z", "phi_x", "phi_y", "phi_z"]
