"""Meta tests: the README and docs/ show today's output, every command is documented."""

from __future__ import annotations

import importlib.util
import json
import re
from pathlib import Path

import click
import numpy as np
import pytest

from eli_vib.cli import cli

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")

spec = importlib.util.spec_from_file_location(
    "update_readme", ROOT / "docs" / "update_readme.py"
)
assert spec and spec.loader
update_readme = importlib.util.module_from_spec(spec)
spec.loader.exec_module(update_readme)
PAGES = {
    p.relative_to(ROOT).as_posix(): p.read_text(encoding="utf-8")
    for p in update_readme.pages()
}
BLOCKS = [
    (page, command, recorded)
    for page, text in PAGES.items()
    for command, recorded in update_readme.blocks(text)
]

COMMAND_PAGES = {"example": "input.md", "schema": "input.md"}
"""Commands documented on a shared page; every other has docs/<command>.md."""


def test_readme_has_console_examples():
    assert len(update_readme.blocks(README)) >= 8  # one per main command


@pytest.mark.parametrize(
    ("page", "command", "recorded"),
    BLOCKS,
    ids=[f"{p}: {c}" for p, c, _ in BLOCKS],
)
def test_documented_output_is_current(page, command, recorded):
    # Regenerate with `python docs/update_readme.py` after a change of output.
    assert update_readme.run(command) == recorded, page


COMMANDS = cli.list_commands(click.Context(cli))  # type: ignore[attr-defined]
"""Every command, those built on first use included (``Commands``)."""


@pytest.mark.parametrize("name", COMMANDS)
def test_every_command_has_help_and_is_in_readme(name):
    command = cli.get_command(click.Context(cli), name)  # type: ignore[attr-defined]
    assert command.help and len(command.help) > 20
    assert f"eli-vib {name}" in README


@pytest.mark.parametrize("name", COMMANDS)
def test_every_command_has_a_docs_page(name):
    page = "docs/" + COMMAND_PAGES.get(name, f"{name}.md")
    assert page in PAGES, f"no {page}"
    assert f"eli-vib {name}" in PAGES[page]
    # The README links it (a tour names where the rest is).
    assert f"]({page})" in README


def test_every_main_command_has_a_real_example_in_the_readme():
    shown = {c.split()[1] for c in (c for c, _ in update_readme.blocks(README))}
    main = set(COMMANDS) - set(COMMAND_PAGES)
    assert main - shown == set()


def test_readme_is_a_tour():
    # Issue 15: at most about 400 lines; the reference lives in docs/.
    # a tour: one example per command and the isolators (issue 16), the
    # reference in docs/
    # and the pictures and the report (issue 17) in a table of six images,
    # random vibration (issue 18): eleven commands, one example each
    assert README.count("\n") <= 500
    assert "is still to come" not in README


LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


@pytest.mark.parametrize("page", sorted(PAGES))
def test_relative_links_resolve(page):
    base = (ROOT / page).parent
    missing = [
        target
        for target in LINK.findall(PAGES[page])
        if "://" not in target and not (base / target).exists()
    ]
    assert missing == []


# A value of round-off size (1e-13 ... 1e-19) or a negative zero in recorded
# output would differ between CPUs and BLAS builds (issue 15, a fresh machine).
ROUND_OFF = re.compile(
    r"(?<![\w.])-?\d(?:\.\d+)?e-(?:1[3-9]|[2-9]\d)\b|(?<![\w.])-0(?:\.0+)?(?![\d.e])"
)


@pytest.mark.parametrize(
    ("page", "command", "recorded"),
    BLOCKS,
    ids=[f"{p}: {c}" for p, c, _ in BLOCKS],
)
def test_no_documented_output_shows_round_off(page, command, recorded):
    assert ROUND_OFF.findall(recorded) == []


def test_round_off_pattern():
    # The pattern of the test above finds what it is meant to, and only that.
    assert ROUND_OFF.findall("p3 = 7.6227       2.3e-16") == ["2.3e-16"]
    assert ROUND_OFF.findall("phi_x -0.000 and -0 N") == ["-0.000", "-0"]
    assert ROUND_OFF.findall("1.2e-08 -0.0974 < 1e-12 a-0 -0.5 1e-6") == []


PYTHON_BLOCK = re.compile(r"```python\n(import eli_vib\n.*?)```", re.DOTALL)


def test_readme_python_api_example_runs(capsys, monkeypatch):
    import eli_vib

    if not hasattr(eli_vib, "load"):
        pytest.skip("eli_vib.load does not exist yet (the library API, issue 15)")
    (code,) = PYTHON_BLOCK.findall(README)
    monkeypatch.chdir(ROOT)  # the example names configs/ relative to the root
    monkeypatch.setenv("ELI_VIB_NO_CACHE", "1")
    exec(compile(code, "README.md", "exec"), {})
    frequencies, passed = capsys.readouterr().out.strip().splitlines()
    # The example's modes (docs/modal.md): 1.2132 ... 2.4266 Hz; the pass
    # limits pass (the README's check of limits-pass.yaml).
    assert frequencies.startswith("[") and "1.213" in frequencies
    assert "2.426" in frequencies
    assert passed == "True"


def test_check_page_limits_snippet_runs_on_the_example(tmp_path, capsys):
    import json

    from eli_vib.cli import main

    snippets = re.findall(r"```yaml\n(limits:\n.*?)```", PAGES["docs/check.md"], re.S)
    assert len(snippets) == 1  # the full reference of the limits
    (tmp_path / "ground-site.csv").write_text(
        (ROOT / "configs" / "ground-site.csv").read_text()
    )
    limits = tmp_path / "limits.yaml"
    limits.write_text(snippets[0])
    platform = str(ROOT / "configs" / "eli-np-platform.yaml")
    code = main(["check", platform, "--limits", str(limits), "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    # The reference's limits are stricter than the example meets (VC-E): a
    # verdict of FAIL (exit 1), not an input error (2), and every kind of
    # limit it lists gives checks (none silently ignored).
    assert code == 1 and doc["passed"] is False
    checks = doc["files"][0]["checks"] if "files" in doc else doc["checks"]
    assert {c["kind"] for c in checks} == {
        "frequency", "mode", "avoid", "separation", "decoupling", "static",
        "tension", "ground", "human", "support_force", "seismic_stroke",
        "seismic_force", "seismic_displacement", "seismic_acceleration",
        "support_load", "stability",
    }  # fmt: skip


def test_readme_gives_the_two_setup_commands():
    assert "pip install . && eli-vib modal configs/eli-np-platform.yaml" in README
    assert "pip install '.[test]' && pytest" in README


def test_every_model_field_has_a_docstring():
    from eli_vib.config.schema import json_schema

    schema = json_schema()
    missing = [
        f"{name}.{field}"
        for name, definition in [*schema["$defs"].items(), ("Platform", schema)]
        for field, prop in definition.get("properties", {}).items()
        if not prop.get("description")
    ]
    assert missing == []


def _yaml_block(starts: str) -> str:
    i = README.index("```yaml\n" + starts)
    return README[i + 8 : README.index("```", i + 8)]


def test_readme_platform_snippet_is_valid():
    from eli_vib.config import build, loader, models

    doc = loader.parse_yaml(_yaml_block("name: Example platform"), "README")
    system = build.to_system(loader.validate(models.Platform, doc))
    # the snippet's numbers as written: 5.4e7 kg on four supports at
    # (+-40, +-15, -3.5) m of 5e8, 5e8, 1.2e9 N/m, radii 10.3, 26.1, 27.9 m
    assert system.mass == 5.4e7
    corners = {(sx * 40.0, sy * 15.0, -3.5) for sx in (1, -1) for sy in (1, -1)}
    assert {tuple(p) for p in system.positions.tolist()} == corners
    assert system.k.tolist() == [[5.0e8, 5.0e8, 1.2e9]] * 4
    want = [5.4e7 * r * r for r in (10.3, 26.1, 27.9)]
    np.testing.assert_allclose(np.diag(system.inertia), want, rtol=1e-15)  # m r^2


def test_readme_limits_snippet_runs_on_the_example(tmp_path, capsys):
    from eli_vib.cli import main

    # The snippet names ground-site.csv relative to itself: put it beside it.
    (tmp_path / "ground-site.csv").write_text(
        (ROOT / "configs" / "ground-site.csv").read_text()
    )
    limits = tmp_path / "limits.yaml"
    limits.write_text(_yaml_block("limits:\n"))
    code = main(
        [
            "check",
            str(ROOT / "configs" / "eli-np-platform.yaml"),
            "--limits",
            str(limits),
            "--format",
            "json",
        ]
    )
    out, err = capsys.readouterr()
    doc = json.loads(out)
    # The example passes them all (exit 0): its six modes lie in 0.8-3 Hz,
    # none within 20 % of 24.5 Hz, its sag m g / (4 kz) = 96.8 mm is below
    # 0.12 m, the symmetric layout loads every support in compression, and
    # the site floor is below VC-C at the laser head; and the built-in
    # stability check (load factor 4 kz b^2 / (W h) ~ 1.4e3) passes.
    assert code == 0, err
    assert [c["name"] for c in doc["checks"] if not c["passed"]] == []
    assert doc["summary"] == {"checks": 21, "failed": 0}
    sag = next(c for c in doc["checks"] if c["name"] == "static: max deflection")
    # 1e-9: a 6x6 solve of the closed form's numbers, round-off only
    assert sag["value"] == pytest.approx(5.41e7 * 9.80665 / (4 * 1.37e9), rel=1e-9)


def test_every_readme_picture_exists_and_the_script_draws_it():
    # issue 17: the README shows each chart, drawn by docs/make_figures.py
    spec = importlib.util.spec_from_file_location(
        "make_figures", ROOT / "docs" / "make_figures.py"
    )
    assert spec is not None and spec.loader is not None
    make_figures = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_figures)
    shown = set(re.findall(r"\]\(docs/img/([^)]+)\)", README))
    assert shown == set(make_figures.PICTURES)
    for name in shown:
        png = (ROOT / "docs" / "img" / name).read_bytes()
        assert png.startswith(b"\x89PNG") and b"eli-vib" in png[:4096]
        assert len(png) < 400_000  # small enough for a README
