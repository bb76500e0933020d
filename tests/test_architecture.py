"""The layout of docs/architecture.md holds: one-way imports, pydantic in config only.

And the sizes that keep the CLI thin and every module readable.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "src" / "eli_vib"

# What each layer may import from eli_vib (besides itself), as in
# docs/architecture.md. "eli_vib" is the package's own conventions module.
ALLOWED = {
    "errors": set(),
    "files": {"eli_vib", "errors"},
    "design": {"eli_vib"},
    "physics": {"eli_vib", "design"},
    "analysis": {"eli_vib", "design", "physics"},
    "checks": {"eli_vib", "design", "physics", "analysis"},
    "config": {"eli_vib", "errors", "files", "design", "physics", "checks"},
    "report": {"eli_vib", "errors", "files", "design", "physics", "analysis", "checks"},
    "api": {
        "eli_vib",
        "errors",
        "files",
        "design",
        "physics",
        "analysis",
        "checks",
        "config",
        "report",
    },
    # the CLI calls the API (and config for `example` and `schema`), nothing deeper
    "cli": {"eli_vib", "errors", "files", "api", "config"},
}

# Function-level imports allowed outside cli.py: heavy optional imports that a
# command may not need (see the comment beside each).
DEFERRED_OK = {
    "rich",
    "matplotlib",
    "difflib",
    "scipy",
    "dask",
}  # difflib: misspelt keys;
# scipy: only long time-domain runs and ill-conditioned groups need it;
# dask: only a study run on a cluster (--scheduler, --workers) needs it
# PyYAML and pydantic (through these modules) stay off the path of a cached file.
# config.study (and the limits and batch checks it imports) only for
# `modal --sensitivity`, off the path of a plain modal analysis; the checks in
# config.cache only to decode cached limits (a cached `modal` never needs them).
# config.models_limits (the limit models and Platform) only where limits are
# validated (`check`, the schema): config.models re-exports them on first use.
# analysis.sensitivity (the derivatives) only for `modal --sensitivity`.
# physics.elastomer, physics.elastomer_frf and analysis.loads in
# analysis.modal only for a platform with stiffness tables or load ratings.
# design.runs (the sweep, simulate and study specifications) when first named.
# physics.air only for a platform with air springs; physics.frf in
# analysis.modal only when a response is asked for (modal alone needs none).
DEFERRED_PREFIXES = ("eli_vib.report.charts_",)
"""The chart modules: imported by the API only to draw."""
DEFERRED_MODULES = {
    "eli_vib.config.psd",  # in config.limits: a ground PSD only
    "eli_vib.api._spectrum_code",  # spectrum --code/--platform only
    "eli_vib.api._modal",  # spectrum --platform only
    "eli_vib.report.spectrum_code",  # spectrum --code/--platform only
    "eli_vib.design.parts",  # air springs and elastomer tables, when first named
    "eli_vib.design.drives",  # harmonic drives, when first named
    "eli_vib.physics.unbalance",  # in config.build: building drives only
    # the simulate:/random: and list-of-supports models, re-exported by
    # config.models / models_base on first use
    "eli_vib.config.models_sections",
    "eli_vib.config.models_supports",
    "eli_vib.physics.air",
    "eli_vib.physics.frf",
    "eli_vib.design.runs",
    "eli_vib.analysis.sensitivity",
    "eli_vib.analysis.loads",
    "eli_vib.physics.elastomer",
    "eli_vib.physics.elastomer_frf",
    "eli_vib.config.loader",
    "eli_vib.config.models",
    "eli_vib.config.models_limits",
    "eli_vib.config",
    "eli_vib.config.study",
    "eli_vib.checks",
}


def modules() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py"))


def name_of(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def layer(module: str) -> str:
    parts = module.split(".")
    return "eli_vib" if len(parts) == 1 else parts[1]


def module_level(tree: ast.Module) -> list[ast.stmt]:
    """Statements run at import, top-level ``if``/``try`` blocks included.

    A fallback import in a top-level ``try`` is at the top; nothing inside a
    function, a class or an ``if TYPE_CHECKING:`` block is.
    """
    out: list[ast.stmt] = []
    todo = list(tree.body)
    while todo:
        node = todo.pop(0)
        out.append(node)
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            continue  # types only: not run
        if isinstance(node, (ast.If, ast.Try)):
            todo += node.body + node.orelse
            if isinstance(node, ast.Try):
                todo += [s for h in node.handlers for s in h.body] + node.finalbody
    return out


def imports(path: Path, *, top_level_only: bool) -> list[tuple[str, int]]:
    """Imported module names with their line, resolved to ``eli_vib.*``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    nodes = module_level(tree) if top_level_only else list(ast.walk(tree))
    out = []
    for node in nodes:
        if isinstance(node, ast.Import):
            out += [(a.name, node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.append((node.module, node.lineno))
            if node.module == "eli_vib":  # from eli_vib import checks
                out += [
                    (f"eli_vib.{a.name}", node.lineno)
                    for a in node.names
                    if (PACKAGE / a.name).is_dir()
                    or (PACKAGE / f"{a.name}.py").exists()
                ]
    return out


def type_checking_lines(path: Path) -> set[int]:
    """Lines of the imports inside ``if TYPE_CHECKING:`` blocks (types only)."""
    lines = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for inner in node.body:
                for sub in ast.walk(inner):
                    if isinstance(sub, (ast.Import, ast.ImportFrom)):
                        lines.add(sub.lineno)
    return lines


@pytest.mark.parametrize("path", modules(), ids=name_of)
def test_module_opens_with_a_one_line_docstring(path):
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8")))
    assert doc, f"{name_of(path)} has no module docstring"
    first = doc.splitlines()[0]
    assert first.endswith(".") and len(first) <= 88


@pytest.mark.parametrize("path", modules(), ids=name_of)
def test_imports_go_one_way(path):
    me = name_of(path)
    allowed = ALLOWED.get(layer(me), set()) | {layer(me)}
    for target, line in imports(path, top_level_only=False):
        if target.startswith("eli_vib"):
            assert layer(target) in allowed, f"{me}:{line} imports {target}"


@pytest.mark.parametrize("path", modules(), ids=name_of)
def test_pydantic_only_in_config(path):
    if layer(name_of(path)) == "config":
        return
    for target, line in imports(path, top_level_only=False):
        assert not target.startswith("pydantic"), f"{name_of(path)}:{line}"


@pytest.mark.parametrize("path", modules(), ids=name_of)
def test_imports_are_at_the_top(path):
    me = name_of(path)
    if layer(me) == "cli":  # commands load the library they need (documented)
        return
    top = set(imports(path, top_level_only=True))
    for target, line in imports(path, top_level_only=False):
        if (target, line) in top:
            continue
        # TYPE_CHECKING blocks and deliberately deferred heavy imports
        guarded = line in type_checking_lines(path)
        deferred = (
            target.split(".")[0] in DEFERRED_OK
            or target in DEFERRED_MODULES
            or target.startswith(DEFERRED_PREFIXES)
        )
        assert guarded or deferred, f"{me}:{line} {target}"


def test_no_import_cycles():
    graph: dict[str, set[str]] = {}
    for path in modules():
        me = name_of(path)
        graph[me] = {
            t
            for t, _ in imports(path, top_level_only=True)
            if t.startswith("eli_vib.") and t != me
        }
    state: dict[str, int] = {}

    def visit(node: str, stack: list[str]) -> None:
        if state.get(node) == 2:
            return
        assert state.get(node) != 1, "import cycle: " + " -> ".join([*stack, node])
        state[node] = 1
        for nxt in graph.get(node, ()):
            visit(nxt, [*stack, node])
        state[node] = 2

    for node in graph:
        visit(node, [])


# --- sizes -------------------------------------------------------------------

CLI_LINES = 680
"""Most lines of the whole CLI (every module of eli_vib/cli together): issue 15
set 600 for its eight analysis commands; issues 17 and 18 added ``report``,
``random`` and the pictures' flags (about 55 lines a command, each body a few
lines: the orchestration stays in the API, which the 40-line limit below
keeps); the group that builds a command when first named (start-up, 15
lines) took the rest."""
CLI_FUNCTION_LINES = 40
"""Most lines of one CLI function, from ``def`` to its end."""
MODULE_LINES = 800
"""Most lines of any module of the package."""
FUNCTION_LINES = 120
"""Most lines of any function of the package."""

# Today's offenders, being split (issue 15): the lead empties these lists.
LONG_MODULES: set[str] = set()
LONG_FUNCTIONS: set[str] = (
    set()
)  # "module.function", e.g. "eli_vib.physics.peaks.find_peaks"


def functions(path: Path) -> list[tuple[str, int]]:
    """(name, lines from def to end) of every function and method in a module."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return [
        (node.name, node.end_lineno - node.lineno + 1)
        for node in ast.walk(tree)
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
        and node.end_lineno is not None
    ]


def lines_of(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines())


def test_the_cli_is_thin():
    cli = [p for p in modules() if layer(name_of(p)) == "cli"]
    assert len(cli) >= 2  # the package is there (the test reads something)
    total = sum(lines_of(p) for p in cli)
    assert total < CLI_LINES, f"eli_vib/cli has {total} lines"
    for path in cli:
        for name, n in functions(path):
            assert n <= CLI_FUNCTION_LINES, f"{name_of(path)}.{name}: {n} lines"


@pytest.mark.parametrize("path", modules(), ids=name_of)
def test_no_module_is_too_long(path):
    if name_of(path) in LONG_MODULES:
        return
    assert lines_of(path) <= MODULE_LINES


@pytest.mark.parametrize("path", modules(), ids=name_of)
def test_no_function_is_too_long(path):
    for name, n in functions(path):
        if f"{name_of(path)}.{name}" not in LONG_FUNCTIONS:
            assert n <= FUNCTION_LINES, f"{name_of(path)}.{name}: {n} lines"


def test_the_size_rules_see_a_long_function(tmp_path):
    # the measure itself: a 130-line function is 130 lines, decorators aside
    body = "".join(f"    x{i} = {i}\n" for i in range(128))
    path = tmp_path / "m.py"
    path.write_text(f"@decorator\ndef f():\n{body}    return 0\n", encoding="utf-8")
    assert functions(path) == [("f", 130)]


def test_the_api_is_reexported_lazily():
    # a fresh interpreter: `import eli_vib` loads neither numpy nor the API
    import subprocess
    import sys

    code = (
        "import sys, eli_vib; "
        "print('numpy' in sys.modules, 'eli_vib.api._modal' in sys.modules); "
        "eli_vib.modal; print('eli_vib.api._modal' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.split() == ["False", "False", "True"]
