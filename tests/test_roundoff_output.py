"""No table shows the last bits of floating point (issue 15, a fresh machine).

The README's ``modal`` blocks once recorded the "rel. diff" column's
round-off (2.3e-16 on one machine, 1.2e-16 on another): the same command must
print the same text on any CPU and BLAS.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from eli_vib.analysis.modal import analyse
from eli_vib.analysis.sensitivity import sensitivity
from eli_vib.config.build import read_platform
from eli_vib.config.study import sensitivity_parameters, study_base
from eli_vib.report import modal as report

ROOT = Path(__file__).resolve().parent.parent
ELI = ROOT / "configs" / "eli-np-platform.yaml"


def test_agreement_is_a_class_below_1e_12():
    # Round-off of either side (a few 1e-16, machine-dependent) reads alike.
    for diff in (0.0, 1.2e-16, 2.3e-16, 3.5e-16, 9.9e-13):
        assert report._agreement(diff) == "< 1e-12"
    # A real disagreement is shown, to two digits.
    assert report._agreement(3.04e-9) == "3.0e-09"
    assert report._agreement(1e-12) == "1.0e-12"


def test_modal_table_shows_no_round_off_of_the_closed_form():
    result = analyse(study_base(read_platform(ELI)).system)
    text = report.modal_table(result, "x.yaml", color=False)
    rows = [line for line in text.splitlines() if " = " in line and "p" in line]
    assert len(rows) == 6  # p1 ... p6 beside each mode
    assert all(row.rstrip().endswith("< 1e-12") for row in rows)
    assert "e-16" not in text and "e-17" not in text


def _sensitivity_text(perturb: float) -> str:
    inp = read_platform(ELI)
    base = study_base(inp)
    result = analyse(base.system)
    sens = sensitivity(result, sensitivity_parameters(inp), base.radii)
    # Move every elasticity by a relative `perturb`, and the exact zeros to
    # about 1e-17, as another BLAS might.
    wobble = perturb * np.cos(np.arange(sens.elasticity.size)).reshape(
        sens.elasticity.shape
    )
    e = sens.elasticity * (1 + wobble) + 1e-2 * wobble
    sens = dataclasses.replace(sens, elasticity=e)
    return report.sensitivity_table(result, sens, color=False)


def test_sensitivity_ranking_does_not_depend_on_round_off():
    # Mode 3 (Z) of the example: body.mass (-0.5) and the vertical stiffness
    # (0.49999999999999994) tie but for round-off, and most inputs move it by
    # exactly 0. A perturbation of 4 ulp either way must not reorder or add rows.
    plain = _sensitivity_text(0.0)
    assert _sensitivity_text(9e-16) == plain
    assert _sensitivity_text(-9e-16) == plain
    # An input that does not move a mode is not listed as "+0.000".
    assert "+0.000" not in plain and "-0.000" not in plain
    lines = plain.splitlines()
    i = next(k for k, line in enumerate(lines) if line.lstrip().startswith("3 (Z)"))
    assert "body.mass" in lines[i]
    assert "supports.symmetric.stiffness.z" in lines[i + 1]
    assert lines[i + 2].lstrip().startswith("4 (phi_z)")
