"""The one conversion, library level: files and flags to a Design, drives and limits.

``eli_vib.config.build`` (``load_design``, ``to_system``, ``SweepOptions``,
``sweep_drives``, ``sweep_grid``) and ``eli_vib.config.limits.load_check``.
Expected values are read from the input files themselves (PyYAML reads
``8.0e8`` as a string, hence the ``float()`` calls), and error positions are
located in the text the test wrote.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from eli_vib import DOF_NAMES
from eli_vib.config.build import (
    MAX_POINTS,
    SweepOptions,
    load_design,
    read_platform,
    sweep_drives,
    sweep_grid,
    to_system,
)
from eli_vib.config.limits import load_check
from eli_vib.design import Damping, Grid, unit_phasor
from eli_vib.errors import FieldError, InputError, UsageError

ROOT = Path(__file__).resolve().parent.parent
ELI = ROOT / "configs" / "eli-np-platform.yaml"
MACHINE = ROOT / "configs" / "machine-on-mounts.yaml"

SMALL = """\
name: small table
body:
  mass: 1000.0
  radii_of_gyration: {x: 1.0, y: 1.3, z: 1.6}
supports:
  symmetric: {a: 1.2, b: 0.7, h: 0.25, stiffness: {x: 1.0e5, y: 1.4e5, z: 2.5e5}}
points:
  top: [0.3, 0.2, 0.1]
  edge: [1.0, -0.5, 0.4]
"""

EXCITATIONS = """\
excitations:
  - {kind: force, direction: z, amplitude: 500, phase: 0, point: motor_bearing}
  - {kind: torque, direction: x, amplitude: 40, phase: 90}
  - {kind: base, direction: Z, amplitude: 1.0e-3, base_input: acceleration}
  - {force: Fy, amplitude: 20, phase: 180, at: [0.1, 0.2, 0.3]}
  - {kind: base, direction: phi_y, amplitude: 2.0e-4, phase: 45}
"""


def read_yaml(path: Path) -> dict:
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def vec(d: dict) -> np.ndarray:
    """An ``{x, y, z}`` mapping of the file as an array (missing keys are 0)."""
    return np.array([float(d.get(a, 0.0)) for a in "xyz"])


def where(text: str, needle: str, nth: int = 1) -> str:
    """``line:col`` (1-based) of the ``nth`` occurrence of ``needle`` in ``text``."""
    at = -1
    for _ in range(nth):
        at = text.index(needle, at + 1)
    line = text.count("\n", 0, at) + 1
    col = at - (text.rfind("\n", 0, at) + 1) + 1
    return f"{line}:{col}"


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def input_lines(call) -> list[str]:
    with pytest.raises(InputError) as info:
        call()
    return info.value.lines


# --- the platform files -----------------------------------------------------


def test_symmetric_layout_from_the_eli_np_file():
    spec = read_yaml(ELI)
    sym = spec["supports"]["symmetric"]
    a, b, h = (float(sym[n]) for n in "abh")
    design = load_design(str(ELI))
    s = design.system

    assert design.source == str(ELI)
    assert s.name == spec["name"] == design.title
    assert s.mass == float(spec["body"]["mass"])
    radii = vec(spec["body"]["radii_of_gyration"])
    np.testing.assert_array_equal(s.inertia, np.diag(s.mass * radii**2))
    # The paper's order: +a+b, -a+b, -a-b, +a-b, all at the support plane -h.
    assert s.support_names == ("+a+b", "-a+b", "-a-b", "+a-b")
    np.testing.assert_array_equal(
        s.positions, [[a, b, -h], [-a, b, -h], [-a, -b, -h], [a, -b, -h]]
    )
    np.testing.assert_array_equal(s.k, np.tile(vec(sym["stiffness"]), (4, 1)))
    np.testing.assert_array_equal(s.c, np.tile(vec(sym["damping"]), (4, 1)))
    np.testing.assert_array_equal(s.kr, np.zeros((4, 3)))
    np.testing.assert_array_equal(s.rotations, np.tile(np.eye(3), (4, 1, 1)))
    assert s.symmetric is not None
    assert (s.symmetric.a, s.symmetric.b, s.symmetric.h) == (a, b, h)
    np.testing.assert_array_equal(s.symmetric.k, vec(sym["stiffness"]))
    assert s.points.keys() == spec["points"].keys()
    for name, p in spec["points"].items():
        np.testing.assert_array_equal(s.points[name], np.array(p, dtype=float))
    # The file gives neither top-level damping nor excitations.
    assert design.damping == Damping()
    assert design.excitations == ()


def test_listed_supports_from_the_machine_file():
    spec = read_yaml(MACHINE)
    sups = spec["supports"]
    s = load_design(str(MACHINE)).system

    assert s.symmetric is None
    assert s.support_names == tuple(x["name"] for x in sups)
    np.testing.assert_array_equal(s.positions, [x["position"] for x in sups])
    np.testing.assert_array_equal(s.k, [vec(x["stiffness"]) for x in sups])
    np.testing.assert_array_equal(s.c, [vec(x["damping"]) for x in sups])
    np.testing.assert_array_equal(
        s.kr, [vec(x.get("rotational_stiffness", {})) for x in sups]
    )
    j = {k: float(v) for k, v in spec["body"]["inertia"].items()}
    np.testing.assert_array_equal(
        s.inertia,
        [
            [j["xx"], j["xy"], j["xz"]],
            [j["xy"], j["yy"], j["yz"]],
            [j["xz"], j["yz"], j["zz"]],
        ],
    )
    for i, x in enumerate(sups):
        # The file tilts supports about y only; the columns of R = Ry(theta)
        # are the support's own axes in body axes.
        rx, theta, rz = x.get("orientation", [0, 0, 0])
        assert rx == rz == 0
        c, sn = math.cos(math.radians(theta)), math.sin(math.radians(theta))
        ry = np.array([[c, 0, sn], [0, 1, 0], [-sn, 0, c]])
        # atol: the same cos and sin computed by another route differ by an ulp.
        np.testing.assert_allclose(s.rotations[i], ry, rtol=0, atol=1e-15)
    for name, p in spec["points"].items():
        np.testing.assert_array_equal(s.points[name], np.array(p, dtype=float))


@pytest.mark.parametrize(
    ("section", "expected"),
    [
        ("damping: {ratio: 0.03}\n", Damping(zeta=0.03)),
        ("damping: {loss_factor: 0.1}\n", Damping(eta=0.1)),
    ],
)
def test_damping_goes_into_the_design(tmp_path, section, expected):
    f = write(tmp_path / "p.yaml", SMALL + section)
    assert load_design(str(f)).damping == expected


def test_six_damping_ratios_become_an_array(tmp_path):
    ratios = [0.01, 0.02, 0.03, 0.04, 0.05, 0.06]
    f = write(tmp_path / "p.yaml", SMALL + f"damping: {{ratio: {ratios}}}\n")
    damping = load_design(str(f)).damping
    assert damping.eta is None
    assert isinstance(damping.zeta, np.ndarray)
    np.testing.assert_array_equal(damping.zeta, ratios)


def test_file_excitations_become_drives(tmp_path):
    f = write(tmp_path / "m.yaml", MACHINE.read_text(encoding="utf-8") + EXCITATIONS)
    spec = read_yaml(f)
    design = load_design(str(f))
    drives = design.excitations
    assert len(drives) == len(spec["excitations"])

    force, torque, floor, shorthand, tilt = drives
    bearing = np.array(spec["points"]["motor_bearing"], dtype=float)
    assert (force.kind, force.index, force.direction) == ("force", 2, "Fz")
    assert force.amplitude == 500
    np.testing.assert_array_equal(force.r, bearing)
    assert force.label == "Fz at motor_bearing"

    assert (torque.kind, torque.index, torque.direction) == ("torque", 0, "Mx")
    assert torque.r is None
    assert torque.amplitude == 40j  # a phase of 90 deg is exactly i

    assert (floor.kind, floor.index, floor.direction) == ("base", 2, "Z")
    assert floor.base_input == "acceleration"
    assert floor.amplitude == float(spec["excitations"][2]["amplitude"])

    # {force: Fy, at: [...]} is shorthand for kind: force, direction: y, point.
    assert (shorthand.kind, shorthand.index, shorthand.direction) == ("force", 1, "Fy")
    np.testing.assert_array_equal(shorthand.r, spec["excitations"][3]["at"])
    # 180 deg gives exactly -amplitude: no 1e-15 imaginary residue to cancel.
    assert shorthand.amplitude == -20
    assert shorthand.amplitude.imag == 0.0

    ex = spec["excitations"][4]
    assert (tilt.kind, tilt.index, tilt.direction) == ("base", 4, "phi_y")
    assert tilt.base_input == "displacement"
    assert tilt.amplitude == float(ex["amplitude"]) * unit_phasor(ex["phase"])
    # rtol: exp(i pi/4) against its exact value (1 + i)/sqrt(2), one rounding each.
    np.testing.assert_allclose(
        tilt.amplitude, float(ex["amplitude"]) * (1 + 1j) / math.sqrt(2), rtol=1e-15
    )


@pytest.mark.parametrize(
    ("phase", "phasor"), [(0, 1), (90, 1j), (180, -1), (270, -1j), (-90, -1j)]
)
def test_unit_phasor_is_exact_at_quarter_turns(phase, phasor):
    assert unit_phasor(phase) == phasor


# --- positioned errors ------------------------------------------------------


def test_duplicate_support_name_is_a_field_error_then_positioned(tmp_path):
    text = """\
body: {mass: 1000.0, radii_of_gyration: {x: 1.0, y: 1.5, z: 1.6}}
supports:
  - name: corner
    position: [1.0, 0.75, -0.4]
    stiffness: {x: 2.0e5, y: 2.0e5, z: 8.0e5}
  - name: corner
    position: [-1.0, 0.75, -0.4]
    stiffness: {x: 2.0e5, y: 2.0e5, z: 8.0e5}
"""
    f = write(tmp_path / "dup.yaml", text)
    message = "duplicate support name 'corner' (also supports[0])"

    platform = read_platform(str(f)).platform
    with pytest.raises(FieldError) as info:
        to_system(platform)
    assert info.value.path == ("supports", 1, "name")
    assert info.value.message == message

    assert input_lines(lambda: load_design(str(f))) == [
        f"{f}:{where(text, 'corner', 2)}: supports[1].name: {message}"
    ]


def test_unknown_point_in_an_excitation(tmp_path):
    tail = (
        "excitations:\n  - {kind: force, direction: z, amplitude: 5, point: nowhere}\n"
    )
    text = SMALL + tail
    f = write(tmp_path / "p.yaml", text)
    assert input_lines(lambda: load_design(str(f))) == [
        f"{f}:{where(text, 'nowhere')}: excitations[0].point: "
        "unknown point 'nowhere' (points: top, edge)"
    ]


@pytest.mark.parametrize(
    ("prefix", "indent", "path"),
    [("limits:\n", "  ", "limits.response[0].point"), ("", "", "response[0].point")],
)
def test_unknown_point_in_a_limits_file(tmp_path, prefix, indent, path):
    # A limits file may hold the limits under 'limits:' or at its top level.
    platform = write(tmp_path / "p.yaml", SMALL)
    text = prefix + "".join(
        indent + line
        for line in (
            "response:\n",
            "  - point: nowhere\n",
            "    ground: {curve: VC-A}\n",
            "    criterion: VC-E\n",
        )
    )
    limits = write(tmp_path / "limits.yaml", text)
    assert input_lines(lambda: load_check(str(platform), str(limits))) == [
        f"{limits}:{where(text, 'nowhere')}: {path}: "
        "unknown point 'nowhere' (points: top, edge)"
    ]


def test_unknown_point_in_inline_limits(tmp_path):
    tail = (
        "limits:\n"
        "  response:\n"
        "    - point: nowhere\n"
        "      ground: {curve: VC-A}\n"
        "      criterion: VC-E\n"
    )
    text = SMALL + tail
    f = write(tmp_path / "p.yaml", text)
    assert input_lines(lambda: load_check(str(f), None)) == [
        f"{f}:{where(text, 'nowhere')}: limits.response[0].point: "
        "unknown point 'nowhere' (points: top, edge)"
    ]


SPECTRUM_LIMITS = """\
limits:
  response:
    - point: top
      ground: {spectrum: site.csv}
      criterion: VC-C
"""


@pytest.mark.parametrize(
    ("bad_row", "cell", "message"),
    [
        (
            "1.1,1e-7,1e-7,1e-7",
            "1.1",
            "1.1 Hz is not a one-third-octave band centre "
            "(1, 1.25, 1.6, 2, 2.5, 3.15, 4 ... Hz)",
        ),
        (
            "1.6,1e-7,-2e-7,1e-7",
            "-2e-7",
            "must be an RMS velocity >= 0 [m/s] (got '-2e-7')",
        ),
    ],
)
def test_bad_spectrum_csv_cell_is_positioned(tmp_path, bad_row, cell, message):
    platform = write(tmp_path / "p.yaml", SMALL)
    limits = write(tmp_path / "limits.yaml", SPECTRUM_LIMITS)
    csv_text = f"band_hz,x,y,z\n1,1e-7,1e-7,1e-7\n1.25,1e-7,1e-7,1e-7\n{bad_row}\n"
    spectrum = write(tmp_path / "site.csv", csv_text)
    assert input_lines(lambda: load_check(str(platform), str(limits))) == [
        f"{spectrum}:{where(csv_text, cell)}: {message}"
    ]


def test_missing_spectrum_file_is_positioned_in_the_limits(tmp_path):
    platform = write(tmp_path / "p.yaml", SMALL)
    limits = write(tmp_path / "limits.yaml", SPECTRUM_LIMITS)
    assert input_lines(lambda: load_check(str(platform), str(limits))) == [
        f"{limits}:{where(SPECTRUM_LIMITS, 'site.csv')}: "
        f"limits.response[0].ground.spectrum: spectrum file {tmp_path / 'site.csv'} "
        "not found"
    ]


# --- load_check: the files a check reads -------------------------------------


def test_load_check_inputs_list_platform_limits_and_spectrum(tmp_path):
    platform = write(tmp_path / "p.yaml", SMALL)
    (tmp_path / "lim").mkdir()
    limits = write(tmp_path / "lim" / "limits.yaml", SPECTRUM_LIMITS)
    spectrum = tmp_path / "lim" / "site.csv"  # relative to the limits file
    shutil.copy(ROOT / "configs" / "ground-site.csv", spectrum)

    run = load_check(str(platform), str(limits))
    assert run.inputs == (str(platform), str(limits), str(spectrum))
    (ground,) = run.limits.ground
    lines = spectrum.read_text(encoding="utf-8").splitlines()
    rows = [r.split(",") for r in lines if not r.startswith("#")][1:]  # header
    np.testing.assert_array_equal(ground.bands_hz, [float(r[0]) for r in rows])
    np.testing.assert_array_equal(ground.ground_rms["z"], [float(r[3]) for r in rows])
    np.testing.assert_array_equal(ground.r, read_yaml(platform)["points"]["top"])


def test_load_check_inputs_of_inline_limits(tmp_path):
    platform = write(tmp_path / "p.yaml", SMALL + SPECTRUM_LIMITS)
    shutil.copy(ROOT / "configs" / "ground-site.csv", tmp_path / "site.csv")
    run = load_check(str(platform), None)
    assert run.inputs == (str(platform), str(tmp_path / "site.csv"))


def test_load_check_of_the_bundled_configs():
    limits = ROOT / "configs" / "limits-pass.yaml"
    run = load_check(str(ELI), str(limits))
    assert run.inputs == (
        str(ELI),
        str(limits),
        str(ROOT / "configs" / "ground-site.csv"),
    )
    spec = read_yaml(limits)["limits"]
    assert run.limits.frequency_min_hz == spec["frequency_hz"]["min"]
    assert run.limits.separation_min_ratio == spec["separation"]["min_ratio"]
    assert [a.name for a in run.limits.avoid] == [a["name"] for a in spec["avoid"]]


# --- sweep flags: drives and grid --------------------------------------------


@pytest.fixture
def with_excitations(tmp_path):
    f = write(tmp_path / "m.yaml", MACHINE.read_text(encoding="utf-8") + EXCITATIONS)
    return load_design(str(f))


def test_flag_excitation_replaces_the_files_and_says_so(with_excitations):
    notes: list[str] = []
    drives = sweep_drives(
        with_excitations,
        SweepOptions(force="Fx", at="control_panel", amplitude=3.0),
        note=notes.append,
    )
    (d,) = drives
    assert (d.kind, d.index, d.amplitude) == ("force", 0, 3.0)
    np.testing.assert_array_equal(d.r, with_excitations.system.points["control_panel"])
    assert len(notes) == 1
    assert "command-line excitation replaces the file's excitations" in notes[0]


def test_without_a_flag_the_files_excitations_are_swept(with_excitations):
    notes: list[str] = []
    drives = sweep_drives(with_excitations, SweepOptions(), note=notes.append)
    assert drives == list(with_excitations.excitations)
    assert notes == []


def test_a_flag_on_a_file_without_excitations_needs_no_note():
    notes: list[str] = []
    (d,) = sweep_drives(
        load_design(str(ELI)),
        SweepOptions(base="phi_x", base_input="velocity", amplitude=2.0),
        note=notes.append,
    )
    assert (d.kind, d.index, d.base_input) == (
        "base",
        DOF_NAMES.index("phi_x"),
        "velocity",
    )
    assert d.amplitude == 2.0
    assert notes == []


def test_no_excitation_at_all_is_a_usage_error():
    with pytest.raises(UsageError, match="no excitation"):
        sweep_drives(load_design(str(ELI)), SweepOptions())


@pytest.mark.parametrize(
    "flags",
    [
        {"torque": "Mx", "force": "Fz"},
        {"force": "Fz", "base": "Z"},
        {"torque": "Mz", "base": "X"},
        {"torque": "My", "force": "Fy", "base": "Y"},
    ],
)
def test_two_excitation_flags_are_a_usage_error(flags):
    with pytest.raises(UsageError, match="give one of --torque, --force and --base"):
        sweep_drives(load_design(str(ELI)), SweepOptions(**flags))


def test_points_up_to_max_points(with_excitations):
    assert sweep_grid(SweepOptions(points=MAX_POINTS)).points == MAX_POINTS
    too_many = SweepOptions(points=MAX_POINTS + 1)
    message = f"--points must be from 2 to {MAX_POINTS} \\(got {MAX_POINTS + 1}\\)"
    with pytest.raises(UsageError, match=message):
        sweep_grid(too_many)
    with pytest.raises(UsageError, match=message):
        sweep_drives(with_excitations, too_many)


def test_grid_of_the_options():
    opt = SweepOptions(f_from_hz=0.0, f_to_hz=25.0, points=51, log=False)
    assert sweep_grid(opt) == Grid(0.0, 25.0, 51, False)


def test_log_grid_from_zero_hz_is_a_usage_error():
    with pytest.raises(UsageError, match="a --log grid needs --from > 0"):
        sweep_grid(SweepOptions(f_from_hz=0.0, log=True))


@pytest.mark.parametrize("base_input", ["velocity", "acceleration"])
def test_floor_velocity_from_zero_hz_is_a_usage_error(base_input):
    opt = SweepOptions(base="Z", base_input=base_input, f_from_hz=0.0, log=False)
    with pytest.raises(UsageError, match="no bounded displacement at 0 Hz"):
        sweep_drives(load_design(str(ELI)), opt)


def test_floor_displacement_from_zero_hz_is_fine():
    opt = SweepOptions(base="Z", f_from_hz=0.0, log=False)
    (d,) = sweep_drives(load_design(str(ELI)), opt)
    assert d.base_input == "displacement"


def test_files_floor_acceleration_from_zero_hz_is_a_usage_error(with_excitations):
    # The file's third excitation is a floor acceleration.
    opt = SweepOptions(f_from_hz=0.0, log=False)
    with pytest.raises(UsageError, match="no bounded displacement at 0 Hz"):
        sweep_drives(with_excitations, opt)
