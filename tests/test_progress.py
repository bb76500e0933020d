"""Progress of long simulate runs: the physics reports, the bar shows late."""

from __future__ import annotations

import io

import numpy as np
from rich.console import Console

from eli_vib.analysis.simulate import model_of
from eli_vib.analysis.simulate import simulate as simulate_design
from eli_vib.config.build import load_design
from eli_vib.physics import transient
from eli_vib.report.common import LateProgress


def test_the_run_reports_every_block_up_to_the_total():
    design = load_design(None)
    calls: list[tuple[int, int]] = []
    x0 = np.array([0.0, 0.0, 0.01, 0.0, 0.0, 0.0])
    simulate_design(
        design,
        0.01,
        1000,
        x0=x0,
        history=False,
        progress=lambda done, total: calls.append((done, total)),
    )
    done = [d for d, _ in calls]
    assert {t for _, t in calls} == {1001}  # samples, the initial one included
    assert done == sorted(done) and done[-1] == 1001


def test_blocks_of_the_physics_are_reported_in_order():
    model = model_of(load_design(None))
    calls: list[int] = []
    transient.simulate(
        model,
        0.01,
        99,
        x0=np.ones(6) * 1e-3,
        chunk=10,
        progress=lambda done, total: calls.append(done),
    )
    assert calls == [*range(10, 100, 10), 100]


def terminal() -> tuple[Console, io.StringIO]:
    out = io.StringIO()
    return Console(file=out, force_terminal=True, width=80), out


def test_the_bar_shows_on_a_terminal_once_the_run_is_long():
    console, out = terminal()
    bar = LateProgress("simulating", after_s=0.0, console=console)
    bar(10, 100)
    assert bar.bar is not None
    bar(60, 100)
    bar.close()
    assert bar.bar is None and "simulating" in out.getvalue()


def test_no_bar_for_a_short_run_or_off_a_terminal():
    console, out = terminal()
    quick = LateProgress("simulating", after_s=60.0, console=console)
    quick(10, 100)  # a minute has not passed
    assert quick.bar is None
    log = io.StringIO()
    piped = LateProgress("simulating", after_s=0.0, console=Console(file=log))
    piped(10, 100)
    piped.close()
    assert piped.bar is None and log.getvalue() == "" and out.getvalue() == ""
