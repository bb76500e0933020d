"""A fast path of ``eli-vib spectrum`` against its plain definition.

``foh_weights`` evaluates each value by its one form (series or closed form);
checked here against the definition written out directly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from eli_vib.physics import foh


def test_foh_weights_take_the_series_or_the_closed_form():
    z = np.array([0.0, 0.1j, -0.3 + 0.2j, 0.49, 0.5, -0.7 + 2j, -30.0 + 5j, 1e-9])
    psi0, psi1 = foh.foh_weights(z)
    for zi, p0, p1 in zip(z.tolist(), psi0, psi1, strict=True):
        if abs(zi) < 0.5:  # the series, term by term as foh_weights sums it
            s0 = s1 = 0j
            power = 1 + 0j
            for n in range(20):
                c = 1.0 / math.factorial(n + 2)
                s1 += c * power
                s0 += (n + 1) * c * power
                power *= zi
            # rel 1e-14: the same sums; numpy's vector loops may round a
            # complex product differently (fused multiply-add): a few ulps
            assert p0 == pytest.approx(s0, rel=1e-14)
            assert p1 == pytest.approx(s1, rel=1e-14)
        else:  # the closed forms of Eq. (3), in Python's own complex arithmetic
            e = complex(math.e) ** zi
            assert p1 == pytest.approx((e - 1 - zi) / zi**2, rel=1e-12)  # cancellation
            assert p0 == pytest.approx(((zi - 1) * e + 1) / zi**2, rel=1e-12)
    # and the two forms agree where they meet (both 1/2 at z = 0)
    assert psi0[0] == psi1[0] == 0.5
    a0, a1 = foh.foh_weights(np.array([0.5 - 1e-12, 0.5]))
    # the closed form's cancellation at |z| = 0.5 costs a few ulps
    assert a0[0] == pytest.approx(a0[1], rel=1e-12)
    assert a1[0] == pytest.approx(a1[1], rel=1e-12)


def test_unit_is_clip_of_nan_to_num():
    # the place within a step: NaN (0/0 of a flat slope) to 0, then [0, 1]
    s = np.array([np.nan, np.inf, -np.inf, -0.0, 0.0, 0.3, 1.0, 1.5, -2.0, 5e-324])
    np.testing.assert_array_equal(foh._unit(s), np.clip(np.nan_to_num(s), 0.0, 1.0))
