"""Fuzzed study, tune and sensitivity command lines: one line and exit 2, never a crash.

The strings are drawn from the grammar of the options (paths, indices,
numbers, units) with mutations (missing parts, signs, huge and tiny values,
junk), against both example layouts.
"""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from eli_vib.cli import main

PLATFORMS = ["configs/eli-np-platform.yaml", "configs/machine-on-mounts.yaml"]
HEADS = [
    "body.mass",
    "body.radii_of_gyration.x",
    "body.inertia.xy",
    "supports.symmetric.a",
    "supports.symmetric.h",
    "supports.symmetric.stiffness.z",
    "supports.symmetric.damping.z",
    "supports[*].stiffness.z",
    "supports[0].position[2]",
    "supports[4].orientation[1]",
    "supports[9].stiffness.x",
    "supports[-1].stiffness.x",
    "supports[*].rotational_stiffness.z",
    "points.laser_head",
    "body",
    "",
    "supports..stiffness",
    "supports[*]",
]
NUMBERS = ["0", "-1", "1e5", "3e6", "1e300", "-1e300", "nan", "inf", "1e-300", "x", ""]


@st.composite
def vary(draw):
    head = draw(st.sampled_from(HEADS))
    a, b = draw(st.sampled_from(NUMBERS)), draw(st.sampled_from(NUMBERS))
    n = draw(st.sampled_from(["2", "3", "1", "0", "-3", "x", "1000000"]))
    return draw(st.sampled_from([f"{head}={a}:{b}:{n}", f"{head}={a}:{b}", head]))


@st.composite
def tolerance(draw):
    head = draw(st.sampled_from(HEADS))
    spec = draw(
        st.sampled_from(
            [
                "±10%",
                "+-5%",
                "normal:5%",
                "normal:1e4",
                "±150%",
                "±0%",
                "normal:-1",
                "uniform:10%",
                "10%",
                "normal:",
                "±x%",
            ]
        )
    )
    return f"{head}={spec}"


def _run(args, capsys):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def _ok(code, err):
    assert code in (0, 1, 2), code
    assert "internal error" not in err and "Traceback" not in err, err
    if code == 2:
        lines = [line for line in err.splitlines() if not line.startswith("warning")]
        assert len(lines) == 1, err


SETTINGS = settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)


@SETTINGS
@given(
    platform=st.sampled_from(PLATFORMS),
    specs=st.lists(vary(), min_size=1, max_size=4),
    log=st.booleans(),
)
def test_vary(platform, specs, log, capsys):
    args = ["study", platform, "--format", "json"]
    for s in specs:
        args += ["--vary", s]
    if log:
        args.append("--log")
    _ok(*_run(args, capsys)[::2])


@SETTINGS
@given(
    platform=st.sampled_from(PLATFORMS),
    specs=st.lists(tolerance(), min_size=1, max_size=3),
    samples=st.sampled_from(["0", "1", "64", "-5"]),
    skip=st.booleans(),
)
def test_tolerance(platform, specs, samples, skip, capsys):
    args = ["study", platform, "--samples", samples, "--format", "json"]
    for s in specs:
        args += ["--tolerance", s]
    if skip:
        args += ["--on-invalid", "skip"]
    _ok(*_run(args, capsys)[::2])


@settings(max_examples=20, deadline=None, suppress_health_check=list(HealthCheck))
@given(
    head=st.sampled_from(HEADS),
    lo=st.sampled_from(NUMBERS),
    hi=st.sampled_from(NUMBERS),
)
def test_tune_free(head, lo, hi, capsys):
    args = [
        "tune",
        "configs/machine-on-mounts.yaml",
        "--limits",
        "configs/limits-machine.yaml",
        "--free",
        f"{head}={lo}:{hi}",
    ]
    _ok(*_run(args, capsys)[::2])
