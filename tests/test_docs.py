"""Meta tests: the README shows today's output, every command is documented."""

from __future__ import annotations

import importlib.util
from pathlib import Path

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
BLOCKS = update_readme.blocks(README)


def test_readme_has_console_examples():
    assert len(BLOCKS) >= 5


@pytest.mark.parametrize(("command", "recorded"), BLOCKS, ids=[c for c, _ in BLOCKS])
def test_readme_output_is_current(command, recorded):
    # Regenerate with `python docs/update_readme.py` after a change of output.
    assert update_readme.run(command) == recorded


@pytest.mark.parametrize("name", sorted(cli.commands))  # type: ignore[attr-defined]
def test_every_command_has_help_and_is_in_readme(name):
    command = cli.commands[name]  # type: ignore[attr-defined]
    assert command.help and len(command.help) > 20
    assert f"eli-vib {name}" in README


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
    build.to_system(loader.validate(models.Platform, doc))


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
        ]
    )
    assert code in (0, 1)  # a verdict, not an input error
