"""``modal --sensitivity`` against finite differences and hand-derived closed forms.

The analytic derivative ``df/dp = phi^T (dK/dp - w^2 dM/dp) phi / (4 pi w)``
is checked two ways that share nothing with it: central differences of the
batched solver (an independent eigen-solution per perturbed design) and the
symmetric layout's closed forms differentiated by hand.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import run_cli

from eli_vib.analysis.modal import analyse
from eli_vib.analysis.sensitivity import sensitivity
from eli_vib.analysis.study import case_arrays, natural_frequencies
from eli_vib.config.build import read_platform
from eli_vib.config.study import sensitivity_parameters, study_base

ELI = "configs/eli-np-platform.yaml"
MACHINE = "configs/machine-on-mounts.yaml"


def _central(base, p, h):
    def f(x):
        return natural_frequencies(case_arrays(base, [p], np.array([[x]])))[0][0]

    b = p.base[0]
    return (f(b + h) - f(b - h)) / (2 * h)


@pytest.mark.parametrize("path", [ELI, MACHINE])
def test_against_central_differences(path):
    inp = read_platform(path)
    base = study_base(inp)
    params = sensitivity_parameters(inp)
    sens = sensitivity(analyse(base.system), params, base.radii)
    assert len(params) == len(sens.parameters) and not sens.undefined
    for i, p in enumerate(params):
        # step: 1e-5 of the value, or of a typical size where the value is 0:
        # 1e4 N m/rad for a rotational spring (a 0.1 N m/rad step moves f by
        # ~1e-8 Hz, far above round-off), 0.1 m for a coordinate
        scale = abs(p.base[0]) or (1e4 if p.target == "kr" else 0.1)
        fd = _central(base, p, 1e-5 * scale)
        a = sens.dfrequency_dp[i]
        # central differences err by O(h^2) ~ 1e-10 relative plus round-off
        # eps f / h; 1e-5 of the largest derivative of the input covers both
        tol = 1e-5 * max(np.max(np.abs(fd)), np.max(np.abs(a)), 1e-300)
        np.testing.assert_allclose(a, fd, atol=tol, err_msg=p.path)


def test_symmetric_closed_forms_by_hand():
    # Bounce f_Z = sqrt(4 kz / m) / 2 pi: df/dkz = f / (2 kz), df/dm = -f / (2 m)
    # (the radii fixed); yaw f_phiz = sqrt(4 (a^2 ky + b^2 kx) / (m rz^2)) / 2 pi:
    # df/da = f a ky / (a^2 ky + b^2 kx), df/drz = -f / rz; elasticities 1/2, -1/2,
    # a^2 ky / (a^2 ky + b^2 kx) and -1.
    inp = read_platform(ELI)
    base = study_base(inp)
    params = sensitivity_parameters(inp)
    sens = sensitivity(analyse(base.system), params, base.radii)
    s = inp.platform.supports.symmetric
    m = inp.platform.body.mass
    rz = inp.platform.body.radii_of_gyration.z
    kx, ky, kz = s.stiffness.x, s.stiffness.y, s.stiffness.z
    f = analyse(base.system).modes
    j_z = f.labels.index("Z")
    j_yaw = f.labels.index("phi_z")
    fz, fyaw = f.frequency_hz[j_z], f.frequency_hz[j_yaw]
    row = {p: i for i, p in enumerate(sens.parameters)}
    d = sens.dfrequency_dp
    e = sens.elasticity
    # rtol: the closed forms and the eigen-solution agree to round-off
    assert d[row["supports.symmetric.stiffness.z"], j_z] == pytest.approx(
        fz / (2 * kz), rel=1e-9
    )
    assert d[row["body.mass"], j_z] == pytest.approx(-fz / (2 * m), rel=1e-9)
    assert e[row["body.mass"], j_yaw] == pytest.approx(-0.5, rel=1e-9)
    share = s.a**2 * ky / (s.a**2 * ky + s.b**2 * kx)
    assert d[row["supports.symmetric.a"], j_yaw] == pytest.approx(
        fyaw * s.a * ky / (s.a**2 * ky + s.b**2 * kx), rel=1e-9
    )
    assert e[row["supports.symmetric.a"], j_yaw] == pytest.approx(share, rel=1e-9)
    assert d[row["body.radii_of_gyration.z"], j_yaw] == pytest.approx(
        -fyaw / rz, rel=1e-9
    )
    # h does not enter the bounce or the yaw: 0 to round-off of the others
    assert abs(d[row["supports.symmetric.h"], j_z]) <= 1e-12 * fz


def test_repeated_and_free_modes_are_undefined(tmp_path, capsys):
    # A square table on four equal springs: (X, phi_y) and (Y, phi_x) repeat
    text = """
body: {mass: 1000, radii_of_gyration: {x: 0.8, y: 0.8, z: 1.1}}
supports:
  symmetric: {a: 1, b: 1, h: 0.5, stiffness: {x: 2.0e5, y: 2.0e5, z: 6.0e5}}
"""
    p = tmp_path / "square.yaml"
    p.write_text(text)
    code, out, err = run_cli(["modal", p, "--sensitivity", "--format", "json"], capsys)
    assert code == 0
    doc = json.loads(out)
    repeated = {j - 1 for cluster in doc["repeated_modes"] for j in cluster}
    assert repeated
    for entry in doc["sensitivity"]:
        for j in range(6):
            value = entry["dfrequency_dp"][j]
            assert (value is None) == (j in repeated), (entry["parameter"], j)
    assert "not defined" in err
    # a free direction: no frequency to move
    free = tmp_path / "free.yaml"
    free.write_text(text.replace("x: 2.0e5, y: 2.0e5", "x: 0, y: 2.0e5"))
    code, out, _ = run_cli(["modal", free, "--sensitivity", "--format", "json"], capsys)
    doc = json.loads(out)
    rigid = [m["index"] - 1 for m in doc["modes"] if m["rigid_body"]]
    assert rigid
    assert all(e["dfrequency_dp"][rigid[0]] is None for e in doc["sensitivity"])


def test_table_lists_the_strongest_inputs(capsys):
    code, out, _ = run_cli(["modal", ELI, "--sensitivity"], capsys)
    assert code == 0
    assert "Sensitivity" in out and "supports.symmetric.stiffness.z" in out
    # the bounce mode's strongest inputs are the mass and kz (elasticity -1/2,
    # +1/2): both on the rows of mode 3 (Z)
    rows = out[out.index("3 (Z)") :].splitlines()[:3]
    assert "body.mass" in rows[0] and "-0.500" in rows[0]
    assert "supports.symmetric.stiffness.z" in rows[1] and "+0.500" in rows[1]
