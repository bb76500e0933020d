"""Closed forms of the symmetric platform against the numeric solver.

Every closed-form quantity of ``eli_vib.closed_form`` is checked against the
generic numeric path (``rigid_body.matrices`` + ``modal.solve_modes`` or
``numpy.linalg.solve``) on random platforms of the paper's layout, plus the
degenerate cases and the printed equations the errata correct.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from eli_vib import DOF_NAMES
from eli_vib.design import SymmetricLayout, System
from eli_vib.physics.closed_form import (
    GRAVITY_KEYS,
    LOADS,
    MODAL_KEYS,
    from_system,
    symmetric_forced,
    symmetric_modal,
    symmetric_stiffness,
)
from eli_vib.physics.modal import solve_modes
from eli_vib.physics.rigid_body import matrices, rotation_matrix

# The closed forms are exact; on these platforms the numeric solver agrees to
# better than 1e-11 (sampled worst case over 20 000 platforms: 8e-13 for the
# smaller roots, whose relative error grows like eps * p2^2 / p1^2, and 1e-11
# for forced responses 5 % from a resonance). 1e-9 keeps a margin of ~100
# while still catching any wrong term, which changes results at the 1e-4
# level or more.
RTOL = 1e-9

# Deterministic (derandomize) and no example database written into the tree.
SETTINGS = settings(deadline=None, max_examples=200, derandomize=True, database=None)


Args = tuple[float, float, float, float, float, float, float, float, float, float]


@dataclass(frozen=True)
class Platform:
    mass: float
    jx: float
    jy: float
    jz: float
    a: float
    b: float
    h: float
    kx: float
    ky: float
    kz: float

    def args(self) -> Args:
        return (
            self.mass,
            self.jx,
            self.jy,
            self.jz,
            self.a,
            self.b,
            self.h,
            self.kx,
            self.ky,
            self.kz,
        )


def log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: 10.0**e)


@st.composite
def platforms(draw: st.DrawFn) -> Platform:
    # Ranges keep the problem well conditioned so that 1e-9 tests the
    # formulas, not the eigensolver: one length scale L sets the radii of
    # gyration and the half-spacings a, b (each within 0.3..3 L) and the depth
    # h (0.05..3 L), and the three stiffnesses lie within a factor 10 of a
    # common k0 (so within 1e-2..1e2 of each other). Then the uncoupled
    # pulsations of a pair differ by at most ~1e4 in p^2, the coupling is
    # never negligible (h >= 0.05 L) and the solver's relative error stays
    # below ~1e-12. Mass and k0/m span many decades because the formulas
    # must be scale-free.
    mass = draw(log_uniform(1e2, 1e8))
    length = draw(log_uniform(0.1, 50.0))
    ix, iy, iz = (draw(log_uniform(0.3, 3.0)) * length for _ in range(3))
    a = draw(log_uniform(0.3, 3.0)) * length
    b = draw(log_uniform(0.3, 3.0)) * length
    h = draw(log_uniform(0.05, 3.0)) * length
    k0 = mass * draw(log_uniform(1.0, 1e6))
    kx, ky, kz = (k0 * draw(log_uniform(0.1, 10.0)) for _ in range(3))
    return Platform(mass, mass * ix**2, mass * iy**2, mass * iz**2, a, b, h, kx, ky, kz)


def build(p: Platform, rotations: np.ndarray | None = None) -> System:
    """Build the paper's platform as a generic System (identity axes)."""
    pos = np.array([[sx * p.a, sy * p.b, -p.h] for sx in (1, -1) for sy in (1, -1)])
    k = np.array([p.kx, p.ky, p.kz])
    return System(
        mass=p.mass,
        inertia=np.diag([p.jx, p.jy, p.jz]),
        positions=pos,
        rotations=np.tile(np.eye(3), (4, 1, 1)) if rotations is None else rotations,
        k=np.tile(k, (4, 1)),
        kr=np.zeros((4, 3)),
        c=np.zeros((4, 3)),
        support_names=("s1", "s2", "s3", "s4"),
        symmetric=SymmetricLayout(a=p.a, b=p.b, h=p.h, k=k, c=np.zeros(3)),
    )


def group_modes(omega: np.ndarray, shapes: np.ndarray, dofs: list[int]) -> list[int]:
    """Columns of the modes living only in ``dofs``, ascending in omega."""
    others = [i for i in range(6) if i not in dofs]
    cols = [j for j in range(6) if np.all(shapes[others, j] == 0.0)]
    return sorted(cols, key=lambda j: omega[j])


def rel(x: float, y: float) -> float:
    return abs(x - y) / abs(y)


def val(r: dict[str, float | None], key: str) -> float:
    """Return a defined entry of a symmetric_modal result."""
    value = r[key]
    assert value is not None
    return value


@SETTINGS
@given(platforms())
def test_modal_matches_numeric_solver(p: Platform) -> None:
    r = symmetric_modal(*p.args())
    assert tuple(r) == MODAL_KEYS + GRAVITY_KEYS
    m, k, _ = matrices(build(p))
    modes = solve_modes(m, k)
    # Uncoupled pulsations are the diagonal of M^-1 K (Table 1).
    diag = np.diag(np.linalg.solve(m, k))
    for i, key in enumerate(("p_X", "p_Y", "p_Z", "p_phi_x", "p_phi_y", "p_phi_z")):
        value = r[key]
        assert value is not None
        assert value**2 == pytest.approx(diag[i], rel=RTOL)
    # Coupling terms against the stiffness entries: alpha = K[X, phi_y]/mass,
    # beta = -K[Y, phi_x]/mass (the paper's sign, see docs/paper-errata.md).
    assert r["alpha_1"] == pytest.approx(k[0, 4] / p.mass, rel=RTOL)
    assert r["alpha_2"] == pytest.approx(k[4, 0] / p.jy, rel=RTOL)
    assert r["beta_1"] == pytest.approx(-k[1, 3] / p.mass, rel=RTOL)
    assert r["beta_2"] == pytest.approx(-k[3, 1] / p.jx, rel=RTOL)
    # Coupled pairs, matched by DOF group and order; mu against the numeric
    # shape's rotation / translation ratio.
    for dofs, keys, mus in (
        ([0, 4], ("p1", "p2"), ("mu1", "mu2")),
        ([1, 3], ("p3", "p4"), ("mu3", "mu4")),
    ):
        cols = group_modes(modes.omega, modes.shapes, dofs)
        assert len(cols) == 2
        for col, key, mu_key in zip(cols, keys, mus, strict=True):
            value, mu = r[key], r[mu_key]
            assert value is not None
            assert mu is not None
            assert value == pytest.approx(modes.omega[col], rel=RTOL)
            shape = modes.shapes[:, col]
            assert mu == pytest.approx(shape[dofs[1]] / shape[dofs[0]], rel=RTOL)
    for dof, key in ((2, "p5"), (5, "p6")):
        (col,) = group_modes(modes.omega, modes.shapes, [dof])
        assert r[key] == pytest.approx(modes.omega[col], rel=RTOL)
    assert r["p5"] == r["p_Z"]
    assert r["p6"] == r["p_phi_z"]
    assert val(r, "p1") <= val(r, "p2")
    assert val(r, "p3") <= val(r, "p4")


@SETTINGS
@given(platforms(), st.floats(0.0, 1.0), st.sampled_from(LOADS))
def test_forced_matches_linear_solve(p: Platform, u: float, load: str) -> None:
    r = symmetric_modal(*p.args())
    poles = np.array([r[f"p{i}"] for i in range(1, 7)], dtype=float)
    lo, hi = math.log10(poles.min() / 10.0), math.log10(poles.max() * 10.0)
    omega = 10.0 ** (lo + u * (hi - lo))
    # Away from resonances (5 % in omega^2), where both forms lose accuracy
    # like 1 / |p^2 - omega^2|; 5 % costs at most ~20 ulps.
    assume(np.min(np.abs(omega**2 / poles**2 - 1.0)) > 0.05)
    m, k, _ = matrices(build(p))
    f = np.zeros(6)
    f[("Fx", "Fy", "Fz", "Mx", "My", "Mz").index(load)] = 2.5
    expected = np.linalg.solve(k - omega**2 * m, f)
    got = symmetric_forced(load, np.array([omega]), *p.args(), amplitude=2.5)
    assert set(got) == set(DOF_NAMES)
    for i, name in enumerate(DOF_NAMES):
        assert got[name].shape == (1,)
        if expected[i] == 0.0:
            # The solve keeps unexcited subsystems exactly zero; so must we.
            assert got[name][0] == 0.0
        else:
            # RTOL: see its definition (worst sampled 1e-11 at 5 % from a pole).
            assert got[name][0] == pytest.approx(expected[i], rel=RTOL)


@SETTINGS
@given(platforms())
def test_from_system_and_stiffness(p: Platform) -> None:
    system = build(p)
    # from_system follows the system's gravity_stiffness (True by default)
    assert from_system(system) == symmetric_modal(*p.args(), gravity=True)
    paper = replace(system, gravity_stiffness=False)
    assert from_system(paper) == symmetric_modal(*p.args())
    _, k, _ = matrices(system)
    # Assembly sums four terms per entry: agreement to a few ulps of the
    # diagonal scale; RTOL is far looser than needed.
    scale = np.sqrt(np.outer(np.diag(k), np.diag(k)))
    paper = symmetric_stiffness(p.a, p.b, p.h, p.kx, p.ky, p.kz)
    assert np.all(np.abs(paper - k) <= RTOL * scale)


@SETTINGS
@given(platforms())
def test_printed_eigenvector_ratios_disagree(p: Platform) -> None:
    """Eqs. (21) and (32) as printed miss the numeric eigenvector."""
    r = symmetric_modal(*p.args())
    m, k, _ = matrices(build(p))
    modes = solve_modes(m, k)
    px2, pphiy2 = val(r, "p_X") ** 2, val(r, "p_phi_y") ** 2
    py2, pphix2 = val(r, "p_Y") ** 2, val(r, "p_phi_x") ** 2
    a1, a2 = val(r, "alpha_1"), val(r, "alpha_2")
    b1, b2 = val(r, "beta_1"), val(r, "beta_2")
    root_x = math.sqrt((px2 - pphiy2) ** 2 + 4.0 * a1 * a2)
    root_y = math.sqrt((py2 - pphix2) ** 2 + 4.0 * b1 * b2)
    printed_21 = -(px2 + pphiy2 + root_x) / (2.0 * a1)
    printed_32 = -(py2 + pphix2 + root_y) / (2.0 * b1)
    col1 = group_modes(modes.omega, modes.shapes, [0, 4])[0]
    col3 = group_modes(modes.omega, modes.shapes, [1, 3])[0]
    mu1 = modes.shapes[4, col1] / modes.shapes[0, col1]
    mu3 = modes.shapes[3, col3] / modes.shapes[1, col3]
    # Printed eq. (21) is off by p_phi_y^2 / |alpha_1|, relatively at least
    # p_phi_y^2 / p_X^2 >= 3.8e-4 in these ranges (docs/paper-errata.md);
    # 1e-4 is safely below that and far above the solver's error.
    assert rel(printed_21, mu1) > 1e-4
    # Printed eq. (32) has even the wrong sign (mu3 < 0, printed > 0).
    assert mu3 < 0.0 < printed_32
    # The corrected forms of docs/paper-errata.md (unstable as written, hence
    # 1e-6: they cancel when p_X ~ p_1), and the module's stable ones.
    assert rel((pphiy2 - px2 - root_x) / (2.0 * a1), mu1) < 1e-6
    assert rel((py2 - pphix2 + root_y) / (2.0 * b1), mu3) < 1e-6
    # Tabular eq. (3) and eq. (24) print K[Y, phi_x] = -4 h k_y: wrong sign.
    assert k[1, 3] == pytest.approx(4.0 * p.h * p.ky, rel=RTOL)


def paper_example() -> Platform:
    return Platform(1e4, 2e4, 3e4, 4e4, 2.0, 1.5, 0.5, 1e6, 2e6, 3e6)


def test_printed_eq26_coefficient_is_wrong() -> None:
    """Eq. (26) carries a spurious factor k_y/m in the p^2 coefficient."""
    p = paper_example()
    r = symmetric_modal(*p.args())
    trace = val(r, "p3") ** 2 + val(r, "p4") ** 2
    ix2 = p.jx / p.mass
    coefficient = (p.ky + (p.b**2 * p.kz + p.h**2 * p.ky) / ix2) * 4.0
    # Sum of roots: one rounding per operation, so 1e-12 is ample.
    assert trace == pytest.approx(coefficient / p.mass, rel=1e-12)
    assert trace != pytest.approx(coefficient * p.ky / p.mass, rel=1e-3)


def test_h_zero_decouples() -> None:
    p = Platform(1e4, 2e4, 3e4, 4e4, 2.0, 1.5, 0.0, 1e6, 2e6, 3e6)
    r = symmetric_modal(*p.args())
    for key in ("alpha_1", "alpha_2", "beta_1", "beta_2"):
        assert r[key] == 0.0
        assert math.copysign(1.0, val(r, key)) == 1.0
    # p_phi_y > p_X and p_phi_x > p_Y here: translation is the lower mode,
    # ratio 0; the pure rotation has no translation, ratio undefined.
    assert val(r, "p_phi_y") > val(r, "p_X")
    assert val(r, "p_phi_x") > val(r, "p_Y")
    assert (r["mu1"], r["mu2"], r["mu3"], r["mu4"]) == (0.0, None, 0.0, None)
    # Exact: with no coupling the root formula reduces to the uncoupled
    # pulsations up to rounding of a few operations.
    assert r["p1"] == pytest.approx(r["p_X"], rel=1e-14)
    assert r["p2"] == pytest.approx(r["p_phi_y"], rel=1e-14)
    assert r["p3"] == pytest.approx(r["p_Y"], rel=1e-14)
    assert r["p4"] == pytest.approx(r["p_phi_x"], rel=1e-14)
    # Softer rotation: the rotation is now the lower mode.
    low = symmetric_modal(1e4, 2e6, 3e6, 4e4, 2.0, 1.5, 0.0, 1e6, 2e6, 3e6)
    assert (low["mu1"], low["mu2"], low["mu3"], low["mu4"]) == (None, 0.0, None, 0.0)
    # Equal uncoupled pulsations: the eigenvectors are not unique.
    same = symmetric_modal(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0)
    assert (same["mu1"], same["mu2"]) == (None, None)
    # Numeric solver: the groups split into singletons at the same values.
    m, k, _ = matrices(build(p))
    omega = solve_modes(m, k).omega
    expected = sorted(val(r, f"p{i}") for i in range(1, 7))
    # Uncoupled: each pulsation is a single sqrt(k/m); 1e-12 is ample.
    np.testing.assert_allclose(omega, expected, rtol=1e-12)


def test_h_zero_forced_finite_at_other_pulsation() -> None:
    p = Platform(1e4, 2e4, 3e4, 4e4, 2.0, 1.5, 0.0, 1e6, 2e6, 3e6)
    r = symmetric_modal(*p.args())
    w = np.array([r["p_X"], r["p_Y"]], dtype=float)
    my = symmetric_forced("My", w, *p.args())
    mx = symmetric_forced("Mx", w, *p.args())
    # One division each: 1e-12 is ample.
    np.testing.assert_allclose(
        my["phi_y"], 1.0 / (p.jy * (val(r, "p_phi_y") ** 2 - w**2)), rtol=1e-12
    )
    np.testing.assert_allclose(
        mx["phi_x"], 1.0 / (p.jx * (val(r, "p_phi_x") ** 2 - w**2)), rtol=1e-12
    )
    assert np.all(my["X"] == 0.0)
    assert np.all(mx["Y"] == 0.0)


def test_zero_vertical_stiffness_gives_free_rocking() -> None:
    p = Platform(1e4, 2e4, 3e4, 4e4, 2.0, 1.5, 0.5, 1e6, 2e6, 0.0)
    r = symmetric_modal(*p.args())
    assert r["p1"] == 0.0
    assert r["p3"] == 0.0
    assert r["p_Z"] == 0.0
    # Free rocking about the support plane: X - h phi_y = 0, Y + h phi_x = 0.
    # A handful of roundings: 1e-12 is ample.
    assert r["mu1"] == pytest.approx(1.0 / p.h, rel=1e-12)
    assert r["mu3"] == pytest.approx(-1.0 / p.h, rel=1e-12)
    m, k, _ = matrices(build(p))
    modes = solve_modes(m, k)
    # The solver has three rigid modes and the same three elastic ones; its
    # eigenvalues of a 1e2..1e3 conditioned block are good to ~1e-13.
    assert int(modes.rigid.sum()) == 3
    elastic = np.sort(modes.omega[~modes.rigid])
    expected = sorted(val(r, key) for key in ("p2", "p4", "p6"))
    np.testing.assert_allclose(elastic, expected, rtol=1e-9)


def test_zero_horizontal_stiffness() -> None:
    p = Platform(1e4, 2e4, 3e4, 4e4, 2.0, 1.5, 0.5, 0.0, 0.0, 3e6)
    r = symmetric_modal(*p.args())
    assert (r["p1"], r["p3"], r["p6"]) == (0.0, 0.0, 0.0)
    assert (r["mu1"], r["mu2"], r["mu3"], r["mu4"]) == (0.0, None, 0.0, None)
    assert r["p2"] == pytest.approx(r["p_phi_y"], rel=1e-14)  # rounding only
    assert r["p4"] == pytest.approx(r["p_phi_x"], rel=1e-14)  # rounding only


def test_all_stiffness_zero_is_free() -> None:
    r = symmetric_modal(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0)
    assert all(r[f"p{i}"] == 0.0 for i in range(1, 7))
    assert all(r[f"mu{i}"] is None for i in range(1, 5))


def test_paper_eq46_form() -> None:
    """Eq. (46), the raw form, agrees with eq. (48) as implemented."""
    p = paper_example()
    w = np.array([0.0, 3.0, 17.0, 60.0])
    got = symmetric_forced("Mx", w, *p.args(), amplitude=7.0)
    den = (4 * p.ky - p.mass * w**2) * (
        4 * (p.b**2 * p.kz + p.h**2 * p.ky) - p.jx * w**2
    ) - 16 * p.h**2 * p.ky**2
    # Cancellation in the raw determinant is mild at these omegas: 1e-10.
    np.testing.assert_allclose(got["Y"], -4 * p.h * p.ky * 7.0 / den, rtol=1e-10)
    np.testing.assert_allclose(
        got["phi_x"], (4 * p.ky - p.mass * w**2) * 7.0 / den, rtol=1e-10
    )


def test_forced_is_vectorised_and_reciprocal() -> None:
    p = paper_example()
    w = np.linspace(0.0, 100.0, 7).reshape(7, 1)
    fx = symmetric_forced("Fx", w, *p.args())
    my = symmetric_forced("My", w, *p.args())
    assert fx["X"].shape == (7, 1)
    # Maxwell reciprocity: phi_y per unit Fx equals X per unit My, same
    # expression in both, so exact.
    np.testing.assert_array_equal(fx["phi_y"], my["X"])


def test_from_system_rejects_non_paper_systems() -> None:
    p = paper_example()
    base = build(p)
    assert from_system(base) is not None
    no_layout = System(**{**base.__dict__, "symmetric": None})
    assert from_system(no_layout) is None
    inertia = base.inertia.copy()
    inertia[0, 1] = inertia[1, 0] = -0.1 * p.jx
    assert from_system(System(**{**base.__dict__, "inertia": inertia})) is None
    # Supports turned 90 deg about z swap their x and y stiffness: not eq. (3).
    turned = rotation_matrix(np.tile([0.0, 0.0, 90.0], (4, 1)))
    assert from_system(build(p, rotations=turned)) is None
    # 180 deg about z leaves every support's stiffness as it was.
    flipped = rotation_matrix(np.tile([0.0, 0.0, 180.0], (4, 1)))
    assert from_system(build(p, rotations=flipped)) == symmetric_modal(
        *p.args(), gravity=True
    )
    kr = np.full((4, 3), 1e3)
    assert from_system(System(**{**base.__dict__, "kr": kr})) is None


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0), "mass must be"),
        ((1.0, 1.0, -1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0), "jy must be"),
        ((1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, -1.0, 1.0), "ky must be"),
        ((1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, math.nan), "kz must be"),
        ((1.0, 1.0, 1.0, 1.0, 1.0, 1.0, math.inf, 1.0, 1.0, 1.0), "h must be"),
    ],
)
def test_invalid_parameters(args: tuple[float, ...], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        symmetric_modal(*args)


def test_unknown_load() -> None:
    with pytest.raises(ValueError, match="load must be one of Mx, My"):
        symmetric_forced("Mq", np.array([1.0]), *paper_example().args())
