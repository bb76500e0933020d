"""Studies on a Dask cluster give the in-process numbers (``eli-vib[dask]``)."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest
from conftest import run_cli

from eli_vib.analysis.distributed import MISSING_DASK, client, evaluate_on
from eli_vib.analysis.study import evaluate
from eli_vib.checks import Limits
from eli_vib.checks.batch import make_verdicts
from eli_vib.config.build import read_platform
from eli_vib.config.study import (
    parse_tolerance,
    resolve_path,
    samples,
    screen,
    study_base,
)

pytest.importorskip("distributed")
# dask.distributed leaves sockets to the garbage collector when a cluster
# closes: not ours to fix, and not a failure of eli-vib
pytestmark = pytest.mark.filterwarnings(
    "ignore::pytest.PytestUnraisableExceptionWarning", "ignore::ResourceWarning"
)

MACHINE = "configs/machine-on-mounts.yaml"


@pytest.fixture(scope="module")
def local_client():
    # one worker process on loopback: the chunks cross a real connection
    with client(None, 1) as c:
        yield c


def test_a_local_cluster_gives_the_in_process_numbers(local_client):
    inp = read_platform(MACHINE)
    base = study_base(inp)
    tol = parse_tolerance("supports[*].stiffness.z=±10%")
    params = [resolve_path(inp, tol.path, "--tolerance", each=True)]
    values = samples(params, [tol], 3000, "sobol", 7)
    limits = Limits(
        frequency_min_hz=3.0, frequency_max_hz=8.5, separation_min_ratio=1.005
    )
    verdicts = make_verdicts(limits, base.system.support_names)
    kw = {"verdicts": verdicts, "screen": screen, "chunk": 700}  # five chunks
    here = evaluate(base, params, values, **kw)
    there = evaluate_on(local_client, base, params, values, **kw)
    # the same chunks, the same numpy: bit for bit
    np.testing.assert_array_equal(here.frequency_hz, there.frequency_hz)
    np.testing.assert_array_equal(here.passed, there.passed)
    np.testing.assert_array_equal(here.margin, there.margin)
    assert here.check_names == there.check_names
    assert 0 < int(np.sum(~here.case_passed)) < 3000  # the check can fail


def test_cli_workers_equal_the_in_process_json(capsys):
    args = [
        "study",
        MACHINE,
        "--tolerance",
        "supports[*].stiffness.x=normal:5%",
        "--samples",
        "2048",
        "--seed",
        "3",
        "--format",
        "json",
    ]
    code, out_local, _ = run_cli(args, capsys)
    assert code == 0
    code, out_dask, err = run_cli([*args, "--workers", "1"], capsys)
    assert code == 0, err
    assert json.loads(out_local) == json.loads(out_dask)


def test_a_missing_dask_is_one_line_and_exit_2(capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "dask.distributed", None)  # import fails
    code, _, err = run_cli(
        [
            "study",
            MACHINE,
            "--tolerance",
            "body.mass=±5%",
            "--samples",
            "16",
            "--workers",
            "1",
        ],
        capsys,
    )
    assert code == 2
    assert err.strip() == f"error: {MISSING_DASK}"
