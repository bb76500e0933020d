"""Fuzzed study, tune and sensitivity command lines: each case's own expected outcome.

The strings are drawn from the grammar of the options (paths, indices,
numbers, units) with mutations (missing parts, signs, huge and tiny values,
junk), against both example layouts. Every drawn part is known to be valid
or invalid for its platform, so each case has one expected outcome: exit 2
with one line for any invalid part, else exit 0 and a table of the expected
size. The cases whose validity depends on the physics (a value that makes
no platform, a tolerance that reaches zero) are spelt out one by one in
:data:`CASES` with their message.
"""

from __future__ import annotations

import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from eli_vib.cli import main

ELI = "configs/eli-np-platform.yaml"
MACHINE = "configs/machine-on-mounts.yaml"
MACHINE_LIMITS = "configs/limits-machine.yaml"
PLATFORMS = [ELI, MACHINE]

# Paths a study can vary on each platform, with a range of values that makes
# a platform at every grid point (and that --log accepts when START > 0).
GOOD_RANGES = {
    ELI: {
        "body.mass": ("5e7", "6e7"),
        # 13.7 m keeps Jx + Jy >= Jz (radii 13.68, 23.17, 26.77: the triangle
        # inequality of the principal moments is nearly tight)
        "body.radii_of_gyration.x": ("13.7", "15"),
        "supports.symmetric.a": ("30", "40"),
        "supports.symmetric.h": ("2", "4"),
        "supports.symmetric.stiffness.z": ("1e9", "1.5e9"),
    },
    MACHINE: {
        "body.mass": ("2000", "3000"),
        "body.inertia.xy": ("-70", "-60"),
        "supports[*].stiffness.z": ("1e6", "2e6"),
        "supports[0].position[2]": ("-0.5", "-0.4"),
        "supports[4].orientation[1]": ("-10", "10"),
        "supports[*].rotational_stiffness.z": ("0", "1e3"),
    },
}
# Paths refused on every platform (not a number, out of range, damping).
BAD_HEADS = [
    "",
    "body",
    "supports..stiffness",
    "supports[*]",
    "supports[9].stiffness.x",
    "supports[-1].stiffness.x",
    "points.laser_head",
    "supports.symmetric.damping.z",
]
# START:STOP:N forms that are refused whatever the path.
BAD_RANGES = [
    "=nan:1:2",
    "=1:inf:2",
    "=x:1:2",
    "=:1:2",
    "=2:1:2",
    "=1:2:1",
    "=1:2:0",
    "=1:2:-3",
    "=1:2:x",
    "=1:2",
    "",
]
GOOD_TOLERANCES = ["±10%", "+-5%", "normal:5%", "uniform:10%"]
BAD_TOLERANCES = ["±150%", "±0%", "normal:-1", "10%", "normal:", "±x%"]
# Paths whose file value is non-zero and whose +-10 % makes a platform.
TOLERANT = {
    ELI: ["body.mass", "supports.symmetric.a", "supports.symmetric.h"],
    MACHINE: ["body.mass", "body.inertia.xy", "supports[*].stiffness.z"],
}


def _run(args):
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in args])
    return code, out.getvalue(), err.getvalue()


def refused(code, err):
    """Exit 2 with one line (besides warnings) that starts ``error:``."""
    assert code == 2, err
    lines = [line for line in err.splitlines() if not line.startswith("warning")]
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert "internal error" not in err and "Traceback" not in err, err


def table(code, out, err, n_cases):
    """Exit 0 and a JSON result of ``n_cases`` grid cases or tolerance samples."""
    assert code == 0, err
    doc = json.loads(out)
    if "cases" in doc:  # a grid
        assert len(doc["cases"]) == n_cases, sorted(doc)
    else:  # a tolerance study: every sample makes a platform here
        assert doc["samples"] == doc["valid_samples"] == n_cases, sorted(doc)


@st.composite
def vary_case(draw):
    """(args, expected cases or None for a refusal) of one study --vary line."""
    platform = draw(st.sampled_from(PLATFORMS))
    good = GOOD_RANGES[platform]
    heads = draw(
        st.lists(st.sampled_from(sorted(good)), min_size=1, max_size=3, unique=True)
    )
    log = draw(st.booleans())
    args = ["study", platform, "--format", "json"]
    n_cases, ok = 1, True
    for head in heads:
        lo, hi = good[head]
        n = draw(st.sampled_from([2, 3]))
        args += ["--vary", f"{head}={lo}:{hi}:{n}"]
        n_cases *= n
        ok &= not (log and float(lo) <= 0)  # --log needs START > 0
    if draw(st.booleans()):  # one part made invalid
        if draw(st.booleans()):
            args += ["--vary", draw(st.sampled_from(BAD_HEADS)) + "=1:2:2"]
        else:
            args += ["--vary", "body.mass" + draw(st.sampled_from(BAD_RANGES))]
        ok = False
    if log:
        args.append("--log")
    return args, n_cases if ok else None


@settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
@given(case=vary_case())
def test_vary(case):
    args, n_cases = case
    code, out, err = _run(args)
    if n_cases is None:
        refused(code, err)
    else:
        table(code, out, err, n_cases)


@st.composite
def tolerance_case(draw):
    platform = draw(st.sampled_from(PLATFORMS))
    heads = draw(
        st.lists(
            st.sampled_from(TOLERANT[platform]), min_size=1, max_size=3, unique=True
        )
    )
    specs = [draw(st.sampled_from(GOOD_TOLERANCES)) for _ in heads]
    samples = draw(st.sampled_from(["1", "64"]))
    ok = True
    bad = draw(st.sampled_from(["none", "spec", "samples", "head"]))
    if bad == "spec":
        specs[0] = draw(st.sampled_from(BAD_TOLERANCES))
        ok = False
    elif bad == "samples":
        samples = draw(st.sampled_from(["0", "-5"]))
        ok = False
    elif bad == "head":
        heads[0] = draw(st.sampled_from(BAD_HEADS))
        ok = False
    args = ["study", platform, "--samples", samples, "--format", "json"]
    for head, spec in zip(heads, specs, strict=True):
        args += ["--tolerance", f"{head}={spec}"]
    if draw(st.booleans()):
        args += ["--on-invalid", "skip"]
    return args, int(samples) if ok else None


@settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
@given(case=tolerance_case())
def test_tolerance(case):
    args, n_cases = case
    code, out, err = _run(args)
    if n_cases is None:
        refused(code, err)
    else:
        table(code, out, err, n_cases)


# issue 18: factors (PATH*=) and common parts of a [*] tolerance. A factor
# of 0.9 to 1.1 on a path whose +-10 % makes a platform makes one too.
GOOD_FACTORS = ["*=0.9:1.1:2", "*=0.95:1.05:3"]
BAD_FACTORS = ["*=1:2", "*=x:1:2", "**=0.9:1.1:2", "*=1.1:0.9:2"]
COMMON = {  # [*] paths of the machine, a common part that keeps +-10 %
    "good": ["±5%,common:5%", "normal:3%,common:2%", "uniform:8%,common:1%"],
    "bad": [
        "±10%,common:",
        "±10%,common:-1%",
        "±10%,common:x%",
        "±60%,common:50%",
        "normal:5%,common:1e3",
        "±10%,shared:5%",
        "±10%,common:5%,common:5%",
    ],
}


@st.composite
def factor_case(draw):
    """(args, expected cases or None) of a study --vary PATH*= line."""
    platform = draw(st.sampled_from(PLATFORMS))
    head = draw(st.sampled_from(TOLERANT[platform]))
    if draw(st.booleans()):
        spec = draw(st.sampled_from(GOOD_FACTORS))
        n = int(spec.rsplit(":", 1)[1])
    else:
        spec, n = draw(st.sampled_from(BAD_FACTORS)), None
    return ["study", platform, "--format", "json", "--vary", head + spec], n


@settings(max_examples=20, deadline=None, suppress_health_check=list(HealthCheck))
@given(case=factor_case())
def test_vary_a_factor(case):
    args, n_cases = case
    code, out, err = _run(args)
    if n_cases is None:
        refused(code, err)
    else:
        table(code, out, err, n_cases)
        doc = json.loads(out)
        assert doc["parameters"][0]["path"].endswith("*")


@settings(max_examples=20, deadline=None, suppress_health_check=list(HealthCheck))
@given(
    good=st.booleans(),
    pick=st.integers(0, 10),
    head=st.sampled_from(["supports[*].stiffness.z", "supports[*].stiffness.x"]),
)
def test_tolerance_with_a_common_part(good, pick, head):
    specs = COMMON["good" if good else "bad"]
    spec = specs[pick % len(specs)]
    args = ["study", MACHINE, "--samples", "16", "--format", "json"]
    code, out, err = _run([*args, "--tolerance", f"{head}={spec}"])
    if good:
        table(code, out, err, 16)
    else:
        refused(code, err)


BAD_FREE = [
    "body=1:2",
    "supports[*].stiffness.z=x:2",
    "supports[*].stiffness.z=2e6:1e6",
    "supports[*].stiffness.z=nan:1e6",
    "supports[*].stiffness.z=1e6",
    "supports.symmetric.a=1:2",
    "supports[9].stiffness.x=1:2",
    "=1:2",
    "points.laser_head=0:1",
    "supports[*].stiffness.z*=0:x",
    "supports[*].rotational_stiffness.x*=0.5:2",  # a factor on 0 keeps it 0
]


@settings(max_examples=20, deadline=None, suppress_health_check=list(HealthCheck))
@given(free=st.sampled_from(BAD_FREE))
def test_tune_free_refused(free):
    refused(*_run(["tune", MACHINE, "--limits", MACHINE_LIMITS, "--free", free])[::2])


# The outcomes that depend on the physics or on the whole command line, one by
# one: (args, exit code, start of the one stderr line or "" for none).
CASES = [
    (
        ["--vary", "body.mass=0:6e7:2"],
        2,
        "error: case 1 (body.mass = 0) makes no platform",
    ),
    (
        ["--vary", "body.mass=1e-300:1:2"],
        2,
        "error: case 1 (body.mass = 1e-300) makes no",
    ),
    (
        ["--vary", "body.mass=1e300:6e7:2"],
        2,
        "error: --vary body.mass=1e300:6e7:2: START",
    ),
    (
        ["--vary", "body.radii_of_gyration.x=1e5:3e6:2"],
        2,
        "error: case 1 (body.radii_of_gyration.x = 100000) makes no platform: the "
        "inertia is not that of a real body",
    ),
    (
        ["--vary", "supports.symmetric.stiffness.z=0:1e9:2"],
        0,
        "",
    ),  # free Z: a 0 Hz mode
    (["--vary", "supports.symmetric.h=-1:3:2"], 0, ""),
    (
        ["--vary", "body.mass=5e7:6e7:2"] * 2,
        2,
        "error: --vary body.mass: sets a number that body.mass sets too",
    ),
    (
        [
            *(
                "--vary",
                "body.mass=5e7:6e7:2",
                "--vary",
                "supports.symmetric.a=30:40:2",
            ),
            *(
                "--vary",
                "supports.symmetric.h=2:4:2",
                "--vary",
                "body.radii_of_gyration.x=14:15:2",
            ),
        ],
        2,
        "error: at most 3 --vary",
    ),
    (["--samples", "64", "--tolerance", "body.mass=normal:1e4"], 0, ""),
    (
        ["--samples", "64", "--tolerance", "body.mass=±150%"],
        2,
        "error: --tolerance body.mass=±150%: ±150% would reach zero or below",
    ),
    (
        [
            "--samples",
            "64",
            "--tolerance",
            "body.mass=±10%",
            "--tolerance",
            "body.mass=±5%",
        ],
        2,
        "error: --tolerance body.mass: sets a number that body.mass sets too",
    ),
]


@pytest.mark.parametrize(("extra", "code", "message"), CASES)
def test_study_case(extra, code, message):
    got, out, err = _run(["study", ELI, "--format", "json", *extra])
    assert got == code, err
    if code == 2:
        refused(got, err)
        assert err.startswith(message), err
    else:
        doc = json.loads(out)
        assert err == "" and len(doc.get("cases", [])) + doc.get("valid_samples", 0) > 0


def test_tolerance_of_a_zero_value_asks_for_an_absolute_sigma():
    code, _, err = _run(
        [
            "study",
            MACHINE,
            "--samples",
            "8",
            "--tolerance",
            "supports[4].orientation[1]=±10%",
        ]
    )
    refused(code, err)
    assert "the file's value is 0, so a relative tolerance is 0" in err


def test_tune_free_within_and_beyond_what_the_limits_allow():
    # The machine's mounts: a vertical stiffness range that holds a design
    # meeting every limit (exit 0), and a mass range that cannot meet the
    # static deflection limit anywhere (exit 1, the FAIL line): every mass in
    # it is worse than the file's (which fails a separation by 1.6 %), so the
    # input design is kept (issue 18: never worse than the input).
    args = ["tune", MACHINE, "--limits", MACHINE_LIMITS, "--free"]
    code, _, err = _run([*args, "supports[*].stiffness.z=1e5:3e6"])
    assert code == 0, err
    code, _, err = _run([*args, "body.mass=1e5:3e6"])
    assert code == 1
    assert err.startswith("FAIL: no values inside the bounds do better than the"), err
    assert "the input design is kept" in err
