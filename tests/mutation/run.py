"""Opt-in mutation run over the physics and checks (not collected by pytest).

Applies one small semantic change at a time (an operator swapped, a
constant changed, an index moved) to a COPY of ``src/`` in a temporary
folder and runs the tests of that module against the copy (``PYTHONPATH``
puts the copy before the editable install), stopping at the first failure.
A mutant is *killed* when a test fails (or the run times out), *survived*
when every test passes. The source tree is never written.

Mutants: the hand-picked list :data:`HAND` (the gaps of issue 15 section
6, each a one-place change) plus mutants generated from the AST of each
module (comparisons, arithmetic, numeric constants, integer subscripts;
docstrings, messages and ``raise`` lines left alone), a fixed sample per
module so that runs are repeatable. The tests of a module run in two
stages: the suite as it was before the independent tests
(``BEFORE``), then ``tests/test_independent_*.py``; a mutant the first
stage kills counts as killed "before" and "after", one only the second
stage kills counts "after" only. So one run gives both scores.

Usage (from the repository root, with the project's venv active)::

    nice python tests/mutation/run.py                  # all modules, 12 + hand each
    nice python tests/mutation/run.py --module physics/modal --sample 20
    python tests/mutation/run.py --list                # print the mutants only

It prints one line per mutant and the kill score per module; survivors are
listed with their diff line, to be judged equivalent or not by hand
(``EQUIVALENT`` records the judged ones).
"""

from __future__ import annotations

import argparse
import ast
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src"
PKG = SRC / "eli_vib"

# The test files that exercise each module, fastest and most telling first.
BEFORE: dict[str, list[str]] = {
    "physics/modal": ["test_modal.py", "test_modal_robust.py", "test_response.py"],
    "physics/rigid_body": ["test_response.py", "test_modal.py", "test_checks.py"],
    "physics/frf": ["test_response.py", "test_sweep_analysis.py", "test_checks.py"],
    "physics/transient": ["test_transient.py"],
    "physics/code_spectra": ["test_seismic.py"],
    "physics/criteria": ["test_criteria.py", "test_checks.py"],
    "physics/rsa": ["test_seismic.py"],
    "checks/modal": ["test_checks.py", "test_check_cli.py"],
    "checks/vibration": ["test_checks.py", "test_check_cli.py"],
}
INDEPENDENT = ["test_independent_physics.py", "test_independent_checks.py"]


@dataclass(frozen=True)
class Mutant:
    """One change: ``old`` replaced by ``new`` at ``line`` (1-based) of ``module``."""

    module: str
    line: int
    old: str
    new: str
    why: str = ""
    file: str = ""
    """The module file changed, when not ``module`` itself."""

    def apply(self, text: str) -> str:
        """The module's text with this change made (exactly one occurrence)."""
        lines = text.splitlines(keepends=True)
        src = lines[self.line - 1]
        if src.count(self.old) < 1:
            raise ValueError(f"{self}: {self.old!r} not on line {self.line}")
        lines[self.line - 1] = src.replace(self.old, self.new, 1)
        return "".join(lines)

    def __str__(self) -> str:
        return f"{self.module}:{self.line}: {self.old!r} -> {self.new!r}"


# (module, text on the line that identifies it, old, new, why): the gaps of
# issue 15 section 6, which no test killed before.
HAND_SPEC = [
    ("physics/rigid_body", "return rz @ ry @ rx", "rz @ ry @ rx", "rx @ ry @ rz",
     "orientation composed Rx Ry Rz"),
    ("physics/rigid_body", "f[3 + d.index] += d.amplitude", "+=", "=",
     "two torques on one axis replace"),
    ("physics/rigid_body", "vec[d.index] += d.amplitude", "+=", "=",
     "two floor displacements on one DOF replace"),
    ("physics/rigid_body", "if principal[0] <= 0:", "<=", "<",
     "singular inertia accepted"),
    ("physics/rigid_body", "if np.any(work > 1e-9 * np.maximum", "1e-9", "1e-3",
     "free-direction load threshold"),
    ("physics/rigid_body", "if np.any(np.abs(free_part) > 1e-9", "1e-9", "1e-3",
     "free-direction load threshold (eigenvalue path)"),
    ("physics/modal", "shapes = shapes * sign", "* sign", "* -sign",
     "mode-shape sign rule inverted"),
    ("physics/modal", "vr = t @ inv_l.T @ y", "inv_l.T", "inv_l",
     "cluster basis with inv(L)"),
    ("physics/modal", "return np.asarray(basis @ np.linalg.inv(lower).T)",
     "np.linalg.inv(lower).T", "np.linalg.inv(lower)", "free basis with inv(L)"),
    ("physics/modal", "def dof_groups(m: np.ndarray, k: np.ndarray, tol: float = 1e-12)",
     "1e-12", "1e-3", "grouping tolerance"),
    ("physics/modal", "FREE_TOL = 1e-9", "1e-9", "1e-4", "free-direction tolerance"),
    ("physics/frf", "COUPLING_TOL = 1e-10", "1e-10", "1e-2", "coupling tolerance"),
    ("physics/frf", "return np.diag(safe_div(1.0, self.kstar))", "self.kstar",
     "self.kstar.real", "static receptance without the loss factor"),
    ("physics/transient", "modal = -self.start * p * np.sin(p * tt)", "-self.start",
     "self.start", "free-vibration velocity sign"),
    ("checks/modal", "passed = distance >= m", ">=", ">", "avoid strict"),
    ("checks/modal", "passed = value >= ratio", ">=", ">", "separation strict"),
    ("checks/modal", "passed = value >= pair.min_ratio", ">=", ">",
     "named separation strict"),
    ("checks/modal", "if ref > n:", ">", ">=", "mode n reported missing"),
    ("checks/modal", "if result.modes.rigid[lo_j] or lo_j == hi_j:",
     "result.modes.rigid[lo_j] or ", "", "free mode in a named pair"),
    ("checks/vibration", "passed = bool(np.all(v <= resp.limit_rms))", "<=", "<",
     "ground strict"),
    ("checks/vibration", "passed = value <= limit", "<=", "<", "comfort strict"),
    ("checks/vibration", "b = int(np.argmax(ratio))", "ratio", "v",
     "governing band by velocity"),
    ("checks/vibration", "limit = criteria.criterion_velocity_rms(check.criterion, "
     "nominal)", "nominal)", "exact)", "criterion at the exact centre"),
    ("checks/vibration", "if resp.undamped_mode[ia, b] >= 0:", ">=", ">",
     "undamped resonance of mode 1 missed"),
]  # fmt: skip

# Where code of a module may have moved to (the mutant still counts for the
# module it was listed under).
MOVED = {"physics/transient": ["physics/free_vibration", "physics/transient_output"]}

# Survivors judged equivalent by reading the code (module, line text, new).
EQUIVALENT: dict[tuple[str, str, str], str] = {
    ("physics/rigid_body", "if np.any(work > 1e-9", "if np.any(work > 1e-08"): (
        "a free-direction load share of 1e-9 or 1e-8: both far above round-off "
        "(1e-16) and below any load a user means; the same verdict for every input"
    ),
    (
        "physics/rigid_body",
        "k = np.asarray(stiffness, dtype=float).reshape(-1",
        "k = np.asarray(stiffness, dtype=float).reshape(-2",
    ): "numpy reads any negative size as the unknown one",
    ("physics/frf", "bad = (w == 0", "bad = (w == 1"): (
        "the careful path at 1 rad/s gives the fast path's value; at 0 rad/s the "
        "fast path's 0/0 of a free mode is nan and is sent to the careful path anyway"
    ),
    (
        "physics/transient",
        "if np.isfinite(cond) and cond <=",
        "if np.isfinite(cond) and cond <",
    ): "a condition number exactly 1e6 (both routes are exact there)",
    (
        "physics/frf",
        "if not np.isfinite(cond) or cond >",
        "if not np.isfinite(cond) or cond >=",
    ): ("a condition number exactly 1e6 (both routes are exact there)"),
    ("physics/rsa", "best = np.zeros(e.shape[1", "best = np.zeros(e.shape[2"): (
        "the zeros broadcast against e[d] to the same shape either way"
    ),
    ("checks/vibration", "inside = (nominal >=", "inside = (nominal >"): (
        "the comparison is guarded by 1e-9: nominal == f_lo passes both"
    ),
    ("physics/criteria", "if exponent >= 0", "if exponent >= 1"): (
        "exponent 0: mantissa * 10**0 and mantissa / 10**0 are the same float"
    ),
}


def module_path(module: str, root: Path = PKG) -> Path:
    return root / (module + ".py")


def hand_mutants(root: Path = PKG) -> list[Mutant]:
    out = []
    for module, marker, old, new, why in HAND_SPEC:
        for place in [module, *MOVED.get(module, [])]:  # a module split in two
            path = module_path(place, root)
            if not path.exists():
                continue
            lines = path.read_text(encoding="utf-8").splitlines()
            found = [i for i, line in enumerate(lines, 1) if marker in line]
            if len(found) == 1:
                out.append(Mutant(module, found[0], old, new, why, place))
                break
        else:
            print(f"warning: {module}: {marker!r} not found once, skipped")
    return out


_CMP = {
    ast.Lt: ("<", "<="),
    ast.LtE: ("<=", "<"),
    ast.Gt: (">", ">="),
    ast.GtE: (">=", ">"),
    ast.Eq: ("==", "!="),
    ast.NotEq: ("!=", "=="),
}
_BIN = {
    ast.Add: ("+", "-"),
    ast.Sub: ("-", "+"),
    ast.Mult: ("*", "/"),
    ast.Div: ("/", "*"),
    ast.Pow: ("**", "*"),
}


def _skipped_lines(tree: ast.AST) -> set[int]:
    """Lines of docstrings, raise statements, f-strings and string constants."""
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Raise | ast.JoinedStr | ast.Assert) or (
            isinstance(node, ast.Constant) and isinstance(node.value, str)
        ):
            end = getattr(node, "end_lineno", node.lineno) or node.lineno
            skip.update(range(node.lineno, end + 1))
    return skip


def generated_mutants(module: str, root: Path = PKG) -> Iterator[Mutant]:
    """Operator swaps, constant and index changes from the module's AST."""
    text = module_path(module, root).read_text(encoding="utf-8")
    lines = text.splitlines()
    tree = ast.parse(text)
    skip = _skipped_lines(tree)
    # -1 in reshape(-1, ...) and similar: numpy reads any negative size alike
    negated = {
        id(n.operand)
        for n in ast.walk(tree)
        if isinstance(n, ast.UnaryOp) and isinstance(n.op, ast.USub)
    }

    def single_line(a: ast.AST, b: ast.AST) -> bool:
        return a.end_lineno == b.lineno == a.lineno and a.lineno not in skip  # type: ignore[attr-defined]

    for node in ast.walk(tree):
        if isinstance(node, ast.Compare) and len(node.ops) == 1:
            pair = _CMP.get(type(node.ops[0]))
            right = node.comparators[0]
            if pair and single_line(node.left, right):
                line = lines[node.lineno - 1]
                gap = line[node.left.end_col_offset : right.col_offset]  # type: ignore[attr-defined]
                if gap.strip() == pair[0]:
                    yield _at(module, node.lineno, line, node.left, right, pair)
        elif isinstance(node, ast.BinOp):
            pair = _BIN.get(type(node.op))
            if pair and single_line(node.left, node.right):
                line = lines[node.lineno - 1]
                gap = line[node.left.end_col_offset : node.right.col_offset]  # type: ignore[attr-defined]
                if gap.strip() == pair[0]:
                    yield _at(module, node.lineno, line, node.left, node.right, pair)
        elif (
            isinstance(node, ast.Constant)
            and type(node.value) in (int, float)
            and id(node) not in negated
            and node.lineno not in skip
            and node.lineno == node.end_lineno
        ):
            line = lines[node.lineno - 1]
            old = line[node.col_offset : node.end_col_offset]
            v = node.value
            if isinstance(v, int):
                new = str(v + 1)
            elif v == 0.0:
                new = "1.0"
            else:
                new = repr(v * 10.0 if abs(v) < 1e-3 else v * 1.5)
            yield Mutant(
                module,
                node.lineno,
                line[: node.end_col_offset],
                line[: node.col_offset] + new,
                f"constant {old} -> {new}",
            )


def _at(
    module: str, lineno: int, line: str, left: ast.AST, right: ast.AST, pair
) -> Mutant:
    start = left.end_col_offset  # type: ignore[attr-defined]
    stop = right.col_offset  # type: ignore[attr-defined]
    gap = line[start:stop]
    new_gap = gap.replace(pair[0], pair[1], 1)
    return Mutant(
        module,
        lineno,
        line[:stop],
        line[:start] + new_gap,
        f"{pair[0]} -> {pair[1]}",
    )


def sample(module: str, n: int, seed: int, root: Path = PKG) -> list[Mutant]:
    every = list(generated_mutants(module, root))
    rng = random.Random(f"{seed}:{module}")
    rng.shuffle(every)
    return sorted(every[:n], key=lambda m: m.line)


def run_tests(copy: Path, files: list[str], timeout: float) -> str:
    """'pass', 'fail' or 'timeout' of pytest over ``files`` against ``copy``."""
    env = dict(os.environ)
    env["PYTHONPATH"] = str(copy)
    env["PYTHONDONTWRITEBYTECODE"] = "1"  # a stale .pyc would run the last mutant
    cmd = [
        sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
        "--no-header", "-o", "addopts=",
        *[str(ROOT / "tests" / f) for f in files],
    ]  # fmt: skip
    try:
        proc = subprocess.run(
            cmd, cwd=ROOT, env=env, capture_output=True, timeout=timeout, check=False
        )
    except subprocess.TimeoutExpired:
        return "timeout"
    return "pass" if proc.returncode == 0 else "fail"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--module", action="append", help="e.g. physics/modal")
    ap.add_argument("--sample", type=int, default=12, help="generated per module")
    ap.add_argument("--seed", type=int, default=15)
    ap.add_argument("--timeout", type=float, default=240.0)
    ap.add_argument("--no-hand", action="store_true")
    ap.add_argument("--pick", help="only mutants whose line or why matches this regex")
    ap.add_argument("--list", action="store_true", help="print the mutants only")
    ap.add_argument(
        "--source",
        choices=("HEAD", "worktree"),
        default="HEAD",
        help="mutate the committed source (default) or the working tree's",
    )
    args = ap.parse_args(argv)
    modules = args.module or list(BEFORE)

    def build(root: Path) -> list[Mutant]:
        out = [] if args.no_hand else hand_mutants(root)
        out = [m for m in out if m.module in modules]
        for mod in modules:
            out += sample(mod, args.sample, args.seed, root)
        if args.pick:
            out = [m for m in out if re.search(args.pick, f"{m} # {m.why}")]
        return out

    mutants = build(PKG)
    if args.list:
        for m in mutants:
            print(m, "#", m.why)
        print(len(mutants), "mutants")
        return 0
    with tempfile.TemporaryDirectory(prefix="eli-vib-mutants-") as tmp:
        copy = Path(tmp) / "src"
        if args.source == "HEAD":
            # the committed source: others' edits in progress are not mutated
            archive = subprocess.run(
                ["git", "-C", str(ROOT), "archive", "HEAD", "src"],
                capture_output=True,
                check=True,
            ).stdout
            subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
        else:
            shutil.copytree(SRC, copy, ignore=shutil.ignore_patterns("__pycache__"))
        probe = subprocess.run(
            [sys.executable, "-c", "import eli_vib; print(eli_vib.__file__)"],
            env={**os.environ, "PYTHONPATH": str(copy)},
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        if not probe.startswith(str(copy)):
            print(f"error: the copy does not shadow the installed package ({probe})")
            return 2
        # Baseline: a test file that fails on the unmutated copy would "kill"
        # every mutant; it is left out (and said).
        files = sorted({f for mod in modules for f in BEFORE[mod]} | set(INDEPENDENT))
        broken = {f for f in files if run_tests(copy, [f], args.timeout) != "pass"}
        for f in sorted(broken):
            print(f"warning: {f} fails without a mutant: left out of this run")
        before_files = {m: [f for f in BEFORE[m] if f not in broken] for m in modules}
        new_files = [f for f in INDEPENDENT if f not in broken]
        mutants = build(copy / "eli_vib")
        score: dict[str, list[int]] = {m: [0, 0, 0, 0] for m in modules}
        survivors: list[Mutant] = []
        for i, mut in enumerate(mutants, 1):
            target = module_path(mut.file or mut.module, copy / "eli_vib")
            original = target.read_text(encoding="utf-8")
            try:
                target.write_text(mut.apply(original), encoding="utf-8")
            except ValueError as exc:
                print(f"skip {exc}")
                continue
            t0 = time.perf_counter()
            try:
                before = run_tests(copy, before_files[mut.module], args.timeout)
                after = before
                if before == "pass":
                    after = run_tests(copy, new_files, args.timeout)
            finally:
                target.write_text(original, encoding="utf-8")
            s = score[mut.module]
            s[0] += 1
            s[1] += before != "pass"
            s[2] += after != "pass"
            key = (mut.module, mut.old.strip(), mut.new.strip())
            if after == "pass":
                if key in EQUIVALENT:
                    s[3] += 1
                else:
                    survivors.append(mut)
            verdict = (
                "killed" if before != "pass" else "KILLED by new" if after != "pass"
                else "SURVIVED"
            )  # fmt: skip
            print(
                f"[{i}/{len(mutants)}] {verdict:14s} {time.perf_counter() - t0:5.1f} s"
                f"  {mut.module}:{mut.line} {mut.why}",
                flush=True,
            )
    print("\nmodule                 mutants  before   after  (non-equivalent)")
    for mod, (n, kb, ka, eq) in score.items():
        if n:
            ne = n - eq
            print(
                f"{mod:22s} {n:7d} {100 * kb / n:6.0f} % {100 * ka / n:6.0f} %"
                f"  {100 * ka / ne if ne else 100:6.0f} % of {ne}"
            )
    if survivors:
        print("\nsurvivors:")
        for mut in survivors:
            print(
                f"  {mut.module}:{mut.line}: ...{mut.old[-50:]!r} -> ...{mut.new[-50:]!r}"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
