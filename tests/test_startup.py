"""What a ``modal`` run imports: only what it needs (start-up time, issue 15).

Timings vary with the machine and its load; the set of modules a run loads
does not. Each test runs the CLI in a fresh interpreter and asserts which
modules are (not) in ``sys.modules`` afterwards: every module named here was
on modal's path once, and costs a measurable part of ``import numpy``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
ELI = ROOT / "configs" / "eli-np-platform.yaml"

# Never on the path of `modal`: the solvers and plots of other commands, the
# checks, the limit models (and the criteria curves their validators use).
NEVER = (
    "scipy",
    "matplotlib",
    "eli_vib.checks",
    "eli_vib.config.models_limits",
    "eli_vib.physics.criteria",
    "eli_vib.config.study",
    "eli_vib.analysis.sensitivity",
)


def modules_after(args: list[str], env: dict[str, str]) -> tuple[set[str], str]:
    """(modules loaded, stdout) of ``eli-vib ARGS`` in a fresh interpreter."""
    probe = (
        "import sys, io, contextlib, json\n"
        "from eli_vib.cli import main\n"
        "out = io.StringIO()\n"
        "with contextlib.redirect_stdout(out):\n"
        f"    code = main({args!r})\n"
        "print(json.dumps([code, sorted(sys.modules), out.getvalue()]))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    )
    code, mods, out = json.loads(done.stdout)
    assert code == 0, done.stderr
    return set(mods), out


@pytest.fixture
def env(tmp_path) -> dict[str, str]:
    """The environment of a user who set nothing (a private, empty cache)."""
    folder = tmp_path / "cache"
    folder.mkdir(mode=0o700)
    base = {
        k: v
        for k, v in os.environ.items()
        if k not in ("ELI_VIB_NO_CACHE", "PYDANTIC_DISABLE_PLUGINS", "COLUMNS")
    }
    return {**base, "ELI_VIB_CACHE_DIR": str(folder)}


def loaded(mods: set[str], name: str) -> bool:
    return any(m == name or m.startswith(name + ".") for m in mods)


def test_a_cold_modal_loads_pydantic_but_nothing_it_does_not_need(env):
    mods, out = modules_after(["modal", str(ELI)], {**env, "ELI_VIB_NO_CACHE": "1"})
    assert "Rigid-body modes" in out  # the run did its work
    assert "pydantic" in mods and "eli_vib.config.models" in mods  # validated
    for name in NEVER:
        assert not loaded(mods, name), name
    # the CLI turns pydantic's plugins off, so their search (importlib.metadata
    # reading every installed package) is never imported
    assert "importlib.metadata" not in mods
    # off a terminal the table is laid out without rich (report.plain)
    assert not loaded(mods, "rich")


def test_a_first_sight_of_a_platform_on_springs_builds_no_isolator_model(env):
    # a symmetric layout without excitations: no air spring, table or drive
    mods, _ = modules_after(["modal", str(ELI)], {**env, "ELI_VIB_NO_CACHE": "1"})
    for name in (
        "eli_vib.design.parts",
        "eli_vib.design.drives",
        "eli_vib.config.isolators",
        "eli_vib.config.elastomer",
        "eli_vib.physics.unbalance",
        "eli_vib.config.models_sections",
        "eli_vib.config.models_supports",
    ):
        assert name not in mods, name


def test_a_cached_modal_loads_neither_yaml_nor_pydantic(env):
    first, out1 = modules_after(["modal", str(ELI)], env)  # fills the cache
    assert "pydantic" in first
    mods, out2 = modules_after(["modal", str(ELI)], env)
    assert out2 == out1  # the same tables from the cache
    for name in (*NEVER, "pydantic", "yaml", "eli_vib.config.loader"):
        assert not loaded(mods, name), name
    assert "eli_vib.config.models" not in mods
    assert not loaded(mods, "rich")  # the table laid out by report.plain
    # a platform on plain springs, no excitations: decoded, not built, so no
    # isolator or drive model (each frozen dataclass costs start-up time)
    for name in (
        "eli_vib.design.parts",
        "eli_vib.design.drives",
        "eli_vib.design.runs",
        "eli_vib.config.isolators",
        "eli_vib.config.elastomer",
        "eli_vib.physics.unbalance",
    ):
        assert name not in mods, name


def test_a_record_spectrum_loads_no_platform_model_and_no_code_spectra(env):
    # `spectrum` of a record alone: no Design, no code spectra, no scipy
    record = ROOT / "tests" / "data" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"
    args = ["spectrum", str(record), "--periods", "0.1:1:5", "--damping", "0.05"]
    mods, out = modules_after(args, env)
    assert "Response spectrum" in out
    for name in (
        *NEVER,
        "pydantic",
        "yaml",
        "eli_vib.design",
        "eli_vib.physics.code_spectra",
        "eli_vib.report.spectrum_code",
    ):
        assert not loaded(mods, name), name


def test_a_run_builds_only_its_own_command():
    # the commands' click options are built when a command is first named
    probe = (
        "import io, contextlib, json\n"
        "from eli_vib.cli import cli, main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    main(['example'])\n"
        "print(json.dumps([sorted(cli.commands), sorted(cli.unbuilt)]))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    ).stdout
    built, unbuilt = json.loads(out)
    assert built == ["example", "schema"]  # plain click commands, always there
    assert "modal" in unbuilt and "check" in unbuilt and len(unbuilt) == 10


def test_check_still_loads_the_limit_models(env):
    limits = ROOT / "configs" / "limits-pass.yaml"
    mods, out = modules_after(["check", str(ELI), "--limits", str(limits)], env)
    assert out  # the report was written
    assert "eli_vib.config.models_limits" in mods


def test_the_limit_models_are_reexported_on_first_use():
    probe = (
        "import sys\n"
        "from eli_vib.config import models\n"
        "before = 'eli_vib.config.models_limits' in sys.modules\n"
        "from eli_vib.config.models import Limits, Platform\n"
        "import eli_vib.config.models_limits as ml\n"
        "print(before, Limits is ml.Limits, Platform is ml.Platform,\n"
        "      issubclass(Platform, models.PlatformCore))\n"
        "try:\n"
        "    models.NoSuchModel\n"
        "except AttributeError as exc:\n"
        "    print(type(exc).__name__)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    ).stdout.split()
    assert out == ["False", "True", "True", "True", "AttributeError"]


PLUGIN_PROBE = (
    "import os, sys\n"
    "from pydantic import BaseModel\n"
    "import eli_vib.config.loader\n"
    "class A(BaseModel):\n"
    "    x: int\n"
    "A(x=1)\n"
    "print('importlib.metadata' in sys.modules)\n"
    "os.environ.pop('PYDANTIC_DISABLE_PLUGINS', None)\n"
    "class B(BaseModel):\n"
    "    y: int\n"
    "B(y=1)\n"  # plugins on now: the real loader answers
    "loader = sys.modules['pydantic.plugin._loader']\n"
    "print('importlib.metadata' in sys.modules, hasattr(loader, 'entry_points'))\n"
)


@pytest.mark.parametrize(
    ("disabled", "expected"),
    [
        # plugins off, then on: no search while off, pydantic's own loader after
        ("__all__", ["False", "True", "True"]),
        # plugins never off: pydantic's own loader from the first validator on
        (None, ["True", "True", "True"]),
    ],
)
def test_pydantic_plugins_are_searched_exactly_when_they_are_on(disabled, expected):
    env = {k: v for k, v in os.environ.items() if k != "PYDANTIC_DISABLE_PLUGINS"}
    if disabled is not None:
        env["PYDANTIC_DISABLE_PLUGINS"] = disabled
    out = subprocess.run(
        [sys.executable, "-c", PLUGIN_PROBE],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    ).stdout.split()
    assert out == expected


def test_with_the_cache_off_the_package_is_not_walked(monkeypatch):
    from eli_vib.config import cache

    monkeypatch.setattr(cache, "_package_digest", None)
    monkeypatch.setenv("ELI_VIB_NO_CACHE", "1")
    assert cache.key(b"design", b"x") == ""
    assert cache._package_digest is None  # no file of the package was read
    monkeypatch.setenv("ELI_VIB_NO_CACHE", "0")  # "0" is on
    assert len(cache.key(b"design", b"x")) == 64  # a SHA-256, in hex
    assert cache._package_digest is not None


def test_any_other_name_of_the_plugin_loader_comes_from_pydantics_own():
    # a later pydantic may ask its loader for more than get_plugins
    probe = (
        "import sys\n"
        "import eli_vib.config.loader\n"
        "stand_in = sys.modules['pydantic.plugin._loader']\n"
        "print('importlib.metadata' in sys.modules, stand_in.PYDANTIC_ENTRY_POINT_GROUP,\n"
        "      sys.modules['pydantic.plugin._loader'] is stand_in,\n"
        "      'importlib.metadata' in sys.modules)\n"
    )
    env = {**os.environ, "PYDANTIC_DISABLE_PLUGINS": "__all__"}
    out = subprocess.run(
        [sys.executable, "-c", probe],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    ).stdout.split()
    assert out == ["False", "pydantic", "False", "True"]
