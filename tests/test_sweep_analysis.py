"""``eli_vib.analysis.sweep.sweep`` against independent answers.

Designs are built directly (no files). The workhorse is a "flat" table: four
identical supports at (+-a, +-b, 0), so that with h = 0 every DOF decouples and
Z is a one-DOF oscillator of mass m, stiffness 4 kz and damping 4 cz, whose
closed forms (transmissibility, static deflection, damped peak) are the
reference. Every tolerance says why it is what it is.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from conftest import make_system

from eli_vib import DOF_NAMES
from eli_vib.analysis.modal import analyse
from eli_vib.analysis.sweep import sweep
from eli_vib.design import Damping, Design, Grid, System, make_drive

MASS = 1200.0
RADII = np.array([1.0, 1.3, 1.6])  # [m], distinct: no repeated frequencies
A, B = 1.2, 0.7
K = np.array([1.0e5, 1.4e5, 2.5e5])  # each support [N/m]
C = np.array([300.0, 450.0, 900.0])  # each support [N s/m]
Z = DOF_NAMES.index("Z")

K_Z = 4 * K[2]  # the four vertical springs in parallel
C_Z = 4 * C[2]
F_N = np.sqrt(K_Z / MASS) / (2 * np.pi)  # undamped bounce frequency [Hz]


def flat_system(c: np.ndarray | None = C) -> System:
    positions = [[A, B, 0.0], [-A, B, 0.0], [-A, -B, 0.0], [A, -B, 0.0]]
    inertia = np.diag(MASS * RADII**2)
    return make_system(MASS, inertia, positions, K, c=c)


def coupled_system() -> System:
    """Five unequal, tilted supports and a full inertia tensor: all DOF couple."""
    positions = [
        [0.95, 0.6, -0.45],
        [0.95, -0.6, -0.45],
        [-1.1, 0.55, -0.5],
        [-1.1, -0.55, -0.5],
        [-0.05, 0.0, -0.48],
    ]
    k = [[3.5e5, 3.5e5, 1.4e6]] * 2 + [[3.0e5, 3.0e5, 1.2e6]] * 2 + [[2e5, 2e5, 9e5]]
    c = [[800, 800, 2500]] * 2 + [[700, 700, 2200]] * 2 + [[500, 500, 1600]]
    inertia = [[820.0, -65.0, 110.0], [-65.0, 1540.0, 24.0], [110.0, 24.0, 1790.0]]
    orientations = [[0, -30, 0]] * 2 + [[0, 30, 0]] * 2 + [[0, 0, 0]]
    return make_system(
        2400.0,
        inertia,
        positions,
        np.array(k),
        c=np.array(c),
        orientations=orientations,
    )


def transmissibility_z(f_hz: np.ndarray, c: float = C_Z) -> np.ndarray:
    """One-DOF floor-to-mass transmissibility (k + i w c) / (k - w^2 m + i w c)."""
    w = 2 * np.pi * f_hz
    return (K_Z + 1j * w * c) / (K_Z - w**2 * MASS + 1j * w * c)


LOG_GRID = Grid(0.1, 50.0, 400, True)


# --- closed forms of the one-DOF bounce -------------------------------------


def test_floor_z_transmissibility_is_the_one_dof_closed_form():
    r = sweep(Design("flat", flat_system()), [make_drive("base", Z, 1.0)], LOG_GRID)
    # rtol: modal superposition of one decoupled mode is the same rational
    # function evaluated in another order: round-off only.
    np.testing.assert_allclose(
        r.response[:, Z], transmissibility_z(r.frequency_hz), rtol=1e-9
    )
    # A vertical floor motion moves nothing else (symmetric layout, h = 0); the
    # bound is round-off relative to the Z motion.
    others = np.delete(np.abs(r.response), Z, axis=1)
    assert others.max() <= 1e-12 * np.abs(r.response[:, Z]).max()


def test_transmissibility_is_the_response_to_a_unit_floor_displacement():
    design = Design("flat", flat_system())
    unit = sweep(design, [make_drive("base", Z, 1.0)], LOG_GRID)
    assert unit.transmissibility is not None
    # Multiplying by a floor displacement of exactly 1 changes nothing.
    np.testing.assert_array_equal(unit.transmissibility, unit.response)

    # Any single floor input has the same transmissibility.
    other = sweep(
        design, [make_drive("base", Z, 0.3, 60.0, base_input="velocity")], LOG_GRID
    )
    np.testing.assert_array_equal(other.transmissibility, unit.transmissibility)


@pytest.mark.parametrize(
    ("base_input", "to_displacement"),
    [
        ("displacement", lambda w: 1.0 + 0j),
        ("velocity", lambda w: 1 / (1j * w)),
        ("acceleration", lambda w: -1 / w**2),
    ],
)
def test_floor_velocity_is_a_displacement_v_over_i_omega(base_input, to_displacement):
    amplitude = 2.5e-3
    r = sweep(
        Design("flat", flat_system()),
        [make_drive("base", Z, amplitude, base_input=base_input)],
        LOG_GRID,
    )
    w = 2 * np.pi * r.frequency_hz
    floor = amplitude * to_displacement(w)
    # rtol: one complex multiplication and division beyond the closed form.
    np.testing.assert_allclose(
        r.response[:, Z], transmissibility_z(r.frequency_hz) * floor, rtol=1e-9
    )


def test_two_floor_inputs_superpose():
    design = Design("flat", flat_system())
    v, d = (
        make_drive("base", Z, 1e-3, base_input="velocity"),
        make_drive("base", Z, 2e-4, 90.0),
    )
    both = sweep(design, [v, d], LOG_GRID)
    assert both.transmissibility is None  # two floor inputs: no single reference
    one, two = sweep(design, [v], LOG_GRID), sweep(design, [d], LOG_GRID)
    # rtol: two evaluation paths of the same linear model, round-off apart;
    # atol: DOF that do not move are 0 up to round-off of the Z motion (~1e-3 m).
    np.testing.assert_allclose(
        both.response, one.response + two.response, rtol=1e-9, atol=1e-18
    )


def test_force_at_the_cm_gives_the_static_deflection_at_0_hz():
    force = 150.0
    r = sweep(
        Design("flat", flat_system()),
        [make_drive("force", 2, force)],
        Grid(0.0, 20.0, 201, False),
    )
    assert r.frequency_hz[0] == 0.0
    # rtol: K^-1 F of one decoupled spring, round-off only.
    np.testing.assert_allclose(r.response[0, Z], force / K_Z, rtol=1e-12)
    assert r.response[0, Z].imag == 0.0  # static: in phase with the load
    # The lowest non-zero frequencies approach the static value continuously:
    # |Q(f)| - F/k ~ (f / fn)^2 F/k, so 1 % of the static value at f << fn.
    low = r.frequency_hz < 0.1 * F_N
    assert low.sum() >= 3
    np.testing.assert_allclose(np.abs(r.response[low, Z]), force / K_Z, rtol=0.011)
    # And the whole receptance is F / (k - w^2 m + i w c); rtol: round-off only.
    w = 2 * np.pi * r.frequency_hz
    np.testing.assert_allclose(
        r.response[:, Z], force / (K_Z - w**2 * MASS + 1j * w * C_Z), rtol=1e-9
    )


def test_floor_displacement_at_0_hz_is_followed_exactly():
    r = sweep(
        Design("flat", flat_system()),
        [make_drive("base", Z, 4e-3)],
        Grid(0.0, 20.0, 101, False),
    )
    # T(0) = 1: the body rides on the floor. rtol: into modal coordinates and
    # back, round-off only.
    np.testing.assert_allclose(r.response[0, Z], 4e-3, rtol=1e-12)


def test_natural_frequencies_inside_the_range_are_grid_points():
    system = coupled_system()
    natural = analyse(system).modes.frequency_hz
    lo, hi = float(natural[1] * 0.99), float(natural[4] * 1.01)
    grid = Grid(lo, hi, 50, True)
    r = sweep(Design("coupled", system), [make_drive("force", 2, 1.0)], grid)
    inside = natural[(natural >= lo) & (natural <= hi)]
    assert inside.size == 4
    assert np.isin(inside, r.frequency_hz).all()  # inserted as they are
    assert not np.isin(natural[[0, 5]], r.frequency_hz).any()
    assert r.frequency_hz.size == grid.points + inside.size
    np.testing.assert_array_equal(r.natural_hz, natural)


# --- peaks ------------------------------------------------------------------


@pytest.mark.parametrize("zeta", [0.005, 0.02, 0.05])
def test_damped_peak_of_the_force_driven_bounce(zeta):
    force = 80.0
    design = Design("flat", flat_system(c=None), Damping(zeta=zeta))
    r = sweep(design, [make_drive("force", 2, force)], LOG_GRID)
    (peak,) = [p for p in r.peaks if p.dof == "Z"]
    # rtol: the peak search refines the frequency to 1e-6 relative (its spec).
    np.testing.assert_allclose(
        peak.frequency_hz, F_N * np.sqrt(1 - 2 * zeta**2), rtol=1e-6
    )
    # |H| is flat at its maximum: a relative frequency error d changes it by
    # about (d / zeta)^2 / 2 <= 2e-8 for d = 1e-6 and zeta >= 0.005.
    np.testing.assert_allclose(
        peak.amplification, 1 / (2 * zeta * np.sqrt(1 - zeta**2)), rtol=1e-7
    )
    # rtol: K^-1 F of one spring, round-off only.
    np.testing.assert_allclose(peak.static_amplitude, force / K_Z, rtol=1e-12)
    # rtol: amplification is amplitude / static, undone by one multiplication.
    np.testing.assert_allclose(
        peak.amplitude, peak.amplification * peak.static_amplitude, rtol=1e-15
    )
    assert peak.transmissibility is None  # a force, not a floor input


def test_floor_transmissibility_peak_is_the_one_dof_closed_form():
    # Base excitation through a spring and a dashpot: |T| peaks at
    # r^2 = (sqrt(1 + 8 zeta^2) - 1) / (4 zeta^2), r = f / fn.
    zeta = 0.1
    c = zeta * 2 * np.sqrt(K_Z * MASS) / 4  # each of the four vertical dashpots
    r = sweep(
        Design("flat", flat_system(c=np.array([0.0, 0.0, c]))),
        [make_drive("base", Z, 1.0)],
        LOG_GRID,
    )
    (peak,) = [p for p in r.peaks if p.dof == "Z"]
    f_peak = F_N * np.sqrt((np.sqrt(1 + 8 * zeta**2) - 1) / (4 * zeta**2))
    # rtol: the peak search refines the frequency to 1e-6 relative (its spec).
    np.testing.assert_allclose(peak.frequency_hz, f_peak, rtol=1e-6)
    # Flat at the maximum: the value is exact to about (1e-6 / zeta)^2.
    t_peak = abs(transmissibility_z(np.array([f_peak]), 4 * c)[0])
    np.testing.assert_allclose(peak.transmissibility, t_peak, rtol=1e-9)


def test_each_peak_is_credited_to_a_mode_that_moves_its_dof():
    system = coupled_system()
    modes = analyse(system).modes
    r = sweep(
        Design("coupled", system, Damping(zeta=0.02)),
        [make_drive("force", 2, 500.0, r=np.array([0.7, 0.2, 0.35]))],
        Grid(1.0, 50.0, 400, True),
    )
    assert {p.dof for p in r.peaks} == set(DOF_NAMES)  # everything couples
    for p in r.peaks:
        assert p.mode is not None and not modes.rigid[p.mode - 1]
        row = np.abs(modes.shapes[DOF_NAMES.index(p.dof)])
        # "Moves" as the peak search means it: above 1e-9 of the DOF's largest
        # entry; here a real share, so ask for 1e-6.
        assert row[p.mode - 1] > 1e-6 * row.max(), p
        assert p.static_amplitude is not None and p.static_amplitude > 0
        assert p.transmissibility is None


def test_floor_input_peaks_carry_the_transmissibility():
    velocity = 3e-4
    r = sweep(
        Design("coupled", coupled_system(), Damping(zeta=0.02)),
        [make_drive("base", DOF_NAMES.index("Y"), velocity, base_input="velocity")],
        Grid(1.0, 50.0, 400, True),
    )
    assert r.peaks
    for p in r.peaks:
        assert p.static_amplitude is None  # no static reference for a floor input
        assert p.transmissibility is not None
        floor = velocity / (2 * np.pi * p.frequency_hz)  # |V / (i w)| at the peak
        # rtol: one multiplication by the floor displacement at the peak.
        np.testing.assert_allclose(p.amplitude, p.transmissibility * floor, rtol=1e-12)
        # Refinement only climbs: the peak is not below the nearest grid value.
        assert r.transmissibility is not None
        t_dof = np.abs(r.transmissibility[:, DOF_NAMES.index(p.dof)])
        nearest = np.argmin(np.abs(r.frequency_hz - p.frequency_hz))
        assert p.transmissibility >= t_dof[nearest]


# --- undamped ---------------------------------------------------------------


def test_undamped_sweep_warns_and_peaks_are_infinite_at_natural_frequencies():
    system = flat_system(c=None)
    modes = analyse(system).modes
    # An off-centre vertical force excites Z, phi_x and phi_y.
    r = sweep(
        Design("flat", system),
        [make_drive("force", 2, 100.0, r=np.array([0.3, 0.2, 0.1]))],
        LOG_GRID,
    )
    assert not r.damped
    assert any(w.startswith("no damping given") for w in r.warnings)
    assert {p.dof for p in r.peaks} == {"Z", "phi_x", "phi_y"}
    for p in r.peaks:
        assert p.amplitude == np.inf
        assert p.amplification == np.inf
        # The natural frequency itself, as inserted into the grid.
        assert p.mode is not None and p.frequency_hz == modes.frequency_hz[p.mode - 1]
        # Every mode of the flat table is one DOF (energy 1 up to round-off).
        assert modes.energy[p.mode - 1, DOF_NAMES.index(p.dof)] > 1 - 1e-9


def test_a_damped_sweep_has_no_warning():
    r = sweep(Design("flat", flat_system()), [make_drive("force", 2, 1.0)], LOG_GRID)
    assert r.damped
    assert r.warnings == []


# --- a modal result handed in -------------------------------------------------


@pytest.mark.parametrize(
    "drive",
    [
        make_drive("base", Z, 1e-3, base_input="acceleration"),
        make_drive("force", 0, 200.0, 30.0, r=np.array([0.5, -0.2, 0.3])),
    ],
    ids=["floor", "force"],
)
def test_passing_the_modal_result_changes_nothing(drive):
    system = coupled_system()
    design = Design(
        "coupled",
        replace(system, points={"p": np.array([0.4, 0.1, 0.6])}),
        Damping(zeta=0.03),
    )
    own = sweep(design, [drive], LOG_GRID)
    given = sweep(
        design, [drive], LOG_GRID, modal_result=analyse(design.system, design.damping)
    )
    np.testing.assert_array_equal(given.frequency_hz, own.frequency_hz)
    np.testing.assert_array_equal(given.response, own.response)
    if own.transmissibility is None:
        assert given.transmissibility is None
    else:
        np.testing.assert_array_equal(given.transmissibility, own.transmissibility)
    for q in ("displacement", "velocity", "acceleration"):
        np.testing.assert_array_equal(given.points["p"][q], own.points["p"][q])
    assert given.peaks == own.peaks
    assert given.warnings == own.warnings


def test_support_stroke_and_force_against_the_one_dof_closed_form():
    # Four identical springs and dampers at h = 0: Z is one DOF. A force F at
    # the CM gives Z = F / (4k - w^2 m + 4 i w c); each support's stroke
    # along its own z is Z and it passes (k + i w c) Z to the floor. A floor
    # displacement A: the stroke is Z - A.
    from conftest import make_system

    from eli_vib.analysis.sweep import sweep
    from eli_vib.design import Design, Grid, make_drive

    m, kz, cz = 1000.0, 2.5e5, 800.0
    pos = np.array(
        [[sx * 1.0, sy * 0.6, 0.0] for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    )
    system = make_system(
        m, np.diag([300.0, 400.0, 500.0]), pos, [1e5, 1e5, kz], c=[0.0, 0.0, cz]
    )
    design = Design("one-dof", system)
    grid = Grid(0.5, 20.0, 200, True)
    for drive in (make_drive("force", 2, 100.0), make_drive("base", 2, 1e-3)):
        result = sweep(design, [drive], grid)
        w = 2 * np.pi * result.frequency_hz
        dyn = kz + 1j * w * cz
        if drive.kind == "force":
            z = 100.0 / (4 * kz - w**2 * m + 4j * w * cz)
            stroke = z
        else:
            z = 1e-3 * 4 * dyn / (4 * kz - w**2 * m + 4j * w * cz)
            stroke = z - 1e-3
        for name in system.support_names:
            s = result.supports[name]
            # 1e-10: round-off of the modal evaluation against the closed form
            np.testing.assert_allclose(s["deformation"][:, 2], stroke, rtol=1e-10)
            np.testing.assert_allclose(s["force"][:, 2], dyn * stroke, rtol=1e-10)


@pytest.mark.parametrize("damping", [C, None])
def test_support_amplitudes_are_the_magnitudes_of_the_complex_route(damping):
    # The summary table reads |stroke| and |force| of all supports at once in
    # real arithmetic; they must be the magnitudes of the complex values the
    # JSON writes, also with an undamped resonance on the grid (inf strokes).
    system = coupled_system() if damping is not None else flat_system(c=None)
    design = Design("amp", system, Damping(eta=0.02 if damping is not None else None))
    # the grid starts on the bounce mode, which Fz drives (undamped: inf)
    bounce = (
        float(analyse(system).modes.frequency_hz[2]) if damping is not None else F_N
    )
    grid = Grid(bounce, bounce * 3, 50, True)
    result = sweep(design, [make_drive("force", 2, 100.0)], grid)
    assert result.supports is not None
    top, at, f_top, _ = result.supports.largest()
    for i, name in enumerate(system.support_names):
        s = result.supports[name]
        stroke, force = np.abs(s["deformation"]), np.abs(s["force"])
        # 1e-12: |a| |b| against |a b|, a few ulps of round-off
        np.testing.assert_allclose(top[i], stroke.max(axis=0), rtol=1e-12)
        np.testing.assert_allclose(f_top[i], force.max(axis=0), rtol=1e-12)
        moving = stroke.max(axis=0) > 0
        np.testing.assert_array_equal(at[i][moving], stroke.argmax(axis=0)[moving])
        assert not np.isnan(f_top).any()
        if damping is None:  # the grid starts on the undamped bounce mode
            assert np.isinf(top[i, 2]) and np.isinf(f_top[i, 2])


# --- a peak row is a resonance, not a shoulder -----------------------------


def _two_modes(f_hz, a1=-1.0, a2=8.0, f1=3.8, f2=7.4, zeta=0.02):
    """One DOF driven through two modes of opposite sign (modal superposition).

    With these weights the curve rises from its static value to a shoulder
    near 2.35 Hz (4 % above static), falls to an anti-resonance near 3.59 Hz,
    then has the two resonances near 3.83 and 7.40 Hz.
    """
    f = np.asarray(f_hz, dtype=float)
    x1, x2 = f / f1, f / f2
    z = a1 / (1 - x1**2 + 2j * zeta * x1) + a2 / (1 - x2**2 + 2j * zeta * x2)
    out = np.zeros((*np.shape(f), 6), dtype=complex)
    out[..., Z] = z
    return out


def test_a_shoulder_below_the_first_mode_is_no_resonance_peak():
    from eli_vib.physics.peaks import find_peaks, frequency_grid

    nat = np.array([3.8, 7.4])
    f = frequency_grid(0.5, 20.0, 400, True, nat)
    amp = np.abs(_two_modes(f)[:, Z])
    # the shoulder is an interior local maximum of the grid (what was listed)
    inner = (amp[1:-1] > amp[:-2]) & (amp[1:-1] >= amp[2:])
    assert np.any(inner & (f[1:-1] < 3.0))
    peaks = find_peaks(f, _two_modes(f), _two_modes, nat)
    assert [(p.dof, p.mode) for p in peaks] == [("Z", 1), ("Z", 2)]
    # each within a few damping bandwidths of its own mode (zeta = 0.02: the
    # neighbour shifts it, by less than 2 zeta)
    for p in peaks:
        assert p.frequency_hz == pytest.approx(nat[p.mode - 1], rel=2 * 0.02)


def test_a_hump_above_the_last_mode_is_no_resonance_peak():
    from eli_vib.physics.peaks import find_peaks, frequency_grid

    # The mirror image: a small negative weight on the upper mode gives an
    # anti-resonance near 8.06 Hz after it and a hump near 9.23 Hz above
    # every natural frequency.
    def drive(f_hz):
        return _two_modes(f_hz, a1=1.0, a2=-0.05)

    nat = np.array([3.8, 7.4])
    f = frequency_grid(0.5, 40.0, 600, True, nat)
    amp = np.abs(drive(f)[:, Z])
    inner = (amp[1:-1] > amp[:-2]) & (amp[1:-1] >= amp[2:])
    assert np.any(inner & (f[1:-1] > 9.0) & (f[1:-1] < 9.5))  # the hump
    peaks = find_peaks(f, drive(f), drive, nat)
    assert [p.mode for p in peaks] == [1, 2]
    for p in peaks:  # zeta = 0.02; the other mode shifts a peak by < 2 zeta
        assert p.frequency_hz == pytest.approx(nat[p.mode - 1], rel=2 * 0.02)


SIX_MOUNTS = """\
name: Machine on six mounts
body:
  mass: 2400.0
  inertia: {xx: 820.0, yy: 1540.0, zz: 1790.0, xy: -65.0, xz: 110.0, yz: 24.0}
supports:
  - {name: fl, position: [0.95, 0.60, -0.45], stiffness: {x: 3.5e5, y: 3.5e5, z: 1.4e6},
     damping: {x: 800, y: 800, z: 2500}, orientation: [0, -30, 0]}
  - {name: fr, position: [0.95, -0.60, -0.45], stiffness: {x: 3.5e5, y: 3.5e5, z: 1.4e6},
     damping: {x: 800, y: 800, z: 2500}, orientation: [0, -30, 0]}
  - {name: rl, position: [-1.10, 0.55, -0.50], stiffness: {x: 3.0e5, y: 3.0e5, z: 1.2e6},
     damping: {x: 700, y: 700, z: 2200}, orientation: [0, 30, 0]}
  - {name: rr, position: [-1.10, -0.55, -0.50], stiffness: {x: 3.0e5, y: 3.0e5, z: 1.2e6},
     damping: {x: 700, y: 700, z: 2200}, orientation: [0, 30, 0]}
  - {name: cl, position: [-0.05, 0.6, -0.48], stiffness: {x: 2.0e5, y: 2.0e5, z: 9.0e5},
     damping: {x: 500, y: 500, z: 1600}}
  - {name: cr, position: [-0.05, -0.6, -0.48], stiffness: {x: 2.0e5, y: 2.0e5, z: 9.0e5},
     damping: {x: 500, y: 500, z: 1600}}
"""


def test_six_mount_machine_lists_no_shoulder_of_mode_1(tmp_path):
    from eli_vib.config.build import load_design

    f = tmp_path / "six.yaml"
    f.write_text(SIX_MOUNTS)
    design = load_design(str(f))
    drive = make_drive("force", 0, r=np.array([-1.2, -0.6, -0.5]))
    result = sweep(design, [drive], Grid(0.1, 100.0, 500, True))
    nat = result.natural_hz
    assert nat[0] == pytest.approx(3.80, abs=0.01)  # the mode 1
    y = DOF_NAMES.index("Y")
    amp = np.abs(result.response[:, y])
    f_hz = result.frequency_hz
    inner = np.flatnonzero((amp[1:-1] > amp[:-2]) & (amp[1:-1] >= amp[2:])) + 1
    assert np.any(f_hz[inner] < 3.6)  # Y's shoulder near 3.5 Hz: a grid maximum
    for p in result.peaks:
        # between a peak and its mode's natural frequency the curve has no
        # valley: the resonance explains the maximum
        j = DOF_NAMES.index(p.dof)
        a = np.abs(result.response[:, j])
        lo, hi = sorted((p.frequency_hz, nat[p.mode - 1]))
        between = np.flatnonzero((f_hz > lo) & (f_hz < hi))
        valleys = [i for i in between if a[i] <= a[i - 1] and a[i] < a[i + 1]]
        assert valleys == [], (p, f_hz[valleys])
    assert not [p for p in result.peaks if p.dof == "Y" and p.frequency_hz < 3.6]
