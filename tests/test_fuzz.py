"""Property test: the CLI survives mutated input files (see fuzz_mutations.py).

Every mutated platform or limits file must give exit code 0, 1 or 2, no
traceback, positioned messages for bad input, valid JSON and a consistent
verdict. ``python tests/fuzz_mutations.py --examples N`` runs the same
mutations at scale and groups the failures.
"""

from __future__ import annotations

import os

import fuzz_mutations as fm
from hypothesis import HealthCheck, Phase, given, settings

# Shrinking reruns the CLI hundreds of times per distinct failure (over a
# minute today); the failure message already shows the lines that the mutation
# changed. ELI_VIB_FUZZ_SHRINK=1 turns shrinking back on.
PHASES = [Phase.explicit, Phase.reuse, Phase.generate, Phase.target]
if os.environ.get("ELI_VIB_FUZZ_SHRINK") == "1":
    PHASES.append(Phase.shrink)


@settings(
    max_examples=300,
    deadline=None,
    phases=PHASES,
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.data_too_large,
        HealthCheck.large_base_example,
        HealthCheck.filter_too_much,
    ],
)
@given(case=fm.cases())
def test_cli_survives_mutated_inputs(case: fm.Case) -> None:
    outcome = fm.execute(case)
    violations = fm.check_outcome(case, outcome)
    by_severity = {1: [], 2: [], 3: [], 4: []}
    for v in violations:
        by_severity[min(fm.SEVERITY.get(v.split(":")[0], 4), 4)].append(v)
    about = (
        f"{case.shell()}  (mutated {case.mutated}: {'; '.join(case.log)})\n"
        f"exit {outcome.code}, exception {outcome.exception}\n"
        f"stderr: {fm._strip_dir(outcome.stderr, outcome)[-600:]!r}\n"
        f"violations: {violations}\n" + fm.reproducer(case, 40)
    )
    # One assert per severity, so that hypothesis reports (and shrinks) each
    # class of failure on its own instead of only the first one it meets.
    assert not by_severity[1], "wrong verdict / exit code / hang\n" + about
    assert not by_severity[2], "exception or traceback, or broken JSON\n" + about
    assert not by_severity[3], "unpositioned or unprefixed message\n" + about
    assert not by_severity[4], "cosmetic\n" + about
