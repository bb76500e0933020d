"""The input models accept, refuse and say exactly what they did before they were made cheaper.

``tests/data/models_golden.json`` was written by ``tests/models_golden.py``
with the models as they were (837bdf3): about 20,000 inputs (every seed of the
fuzzer and two of its own, each node replaced by text, a negative number,
zero, 1e300, true, null, a list or a mapping, each key dropped, misspelt or
an unknown one added), validated by every model a command uses (the platform
as ``modal`` and as ``check`` read it, the limits, a mount catalog), and both
JSON Schemas. Compared exactly: the error lines (position, field path,
wording, order), a digest of every valid model's ``repr`` (each value and
class), the schemas as ``eli-vib schema`` prints them. When a group differs,
``python tests/models_golden.py --full`` at both versions shows the lines.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pydantic
import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import models_golden  # noqa: E402  (its folder is put on the path above)

GOLDEN = json.loads((HERE / "data" / "models_golden.json").read_text(encoding="utf-8"))
GOLDEN_PYDANTIC = "2.14.4"
"""The pydantic the golden file was written with: its error texts and schemas
are part of what is compared, and another release may word them otherwise
(the models' own behaviour is tested elsewhere against every pydantic)."""

pytestmark = pytest.mark.skipif(
    pydantic.VERSION != GOLDEN_PYDANTIC,
    reason=f"the golden file was written with pydantic {GOLDEN_PYDANTIC}",
)


def test_schemas_are_unchanged():
    from eli_vib.config.schema import json_schema

    # as ``eli-vib schema`` prints them: the keys' order is compared too
    for now, before in (
        (json_schema(), GOLDEN["schema"]),
        (json_schema(limits_file=True), GOLDEN["schema_limits"]),
    ):
        assert now == before
        assert json.dumps(now, indent=2) == json.dumps(before, indent=2)


def _compare(now: dict[str, str]) -> None:
    assert set(now) == set(GOLDEN["cases"])
    changed = [g for g in now if now[g] != GOLDEN["cases"][g]]
    assert not changed, changed[:20]


def test_the_schemas_after_validating_files_are_unchanged():
    # Models built with their own validators first (every section given),
    # then `whole_schemas`: each is rebuilt after the models it uses.
    code = (
        "import json, sys\n"
        "sys.path.insert(0, 'tests')\n"
        "import models_golden\n"
        "from eli_vib.config import loader, models\n"
        "for text in models_golden.EXTRA_SEEDS.values():\n"
        "    loader.validate(models.Platform, loader.parse_yaml(text, 'f.yaml'))\n"
        "from eli_vib.config.schema import json_schema\n"
        "print(json.dumps([json_schema(), json_schema(limits_file=True)]))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        cwd=HERE.parent,
    ).stdout
    platform, limits = json.loads(out)
    assert json.dumps(platform) == json.dumps(GOLDEN["schema"])
    assert json.dumps(limits) == json.dumps(GOLDEN["schema_limits"])


def test_every_group_of_inputs_gives_what_it_gave():
    # In a fresh interpreter: each model builds its validator on first use,
    # nested models given by the file their own (the state of every command).
    out = subprocess.run(
        [sys.executable, str(HERE / "models_golden.py")],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "PYDANTIC_DISABLE_PLUGINS": "__all__"},
    ).stdout
    _compare(json.loads(out)["cases"])


def test_every_group_gives_the_same_with_whole_schemas():
    # After `eli-vib schema` (whole_schemas): every model with its nested
    # models' validators inlined, as pydantic builds them without the marker.
    from eli_vib.config import models_base

    models_base.whole_schemas()
    _compare(models_golden.golden()["cases"])


def test_a_platform_builds_only_the_models_it_gives():
    # What makes the first validation cheap: the example has no `simulate:`,
    # `random:`, `damping:`, `excitations:` nor a list of supports. (Asking
    # `models` for the section models below defines them, unbuilt.)
    code = (
        "import sys\n"
        "from eli_vib.config import build, models\n"
        "build.read_platform('configs/eli-np-platform.yaml')\n"
        "print('eli_vib.config.models_sections' in sys.modules,"
        " 'eli_vib.config.models_supports' in sys.modules)\n"
        "names = ('PlatformCore', 'SymmetricBlock', 'SeismicSection', 'Radii',"
        " 'SimulateSection', 'RandomSection', 'Support', 'Excitation', 'ModalDamping',"
        " 'Inertia')\n"
        "print(' '.join(n for n in names if getattr(models, n).__pydantic_complete__))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        cwd=HERE.parent,
    ).stdout
    defined, built = out.split("\n", 1)
    # the simulate:, random: and supports' models not even defined
    assert defined == "False False"
    assert built.split() == [
        "PlatformCore",
        "SymmetricBlock",
        "SeismicSection",
        "Radii",
    ]


def test_the_golden_file_can_fail():
    # The comparison is not vacuous: one changed message changes its group.
    groups: dict[str, list[object]] = {}
    for group, label, model, doc, base in models_golden.cases():
        if group.startswith("eli-np-platform.yaml|core|body/mass"):
            groups.setdefault(group, []).append(
                [label, models_golden.outcome(model, doc, base)]
            )
    ((group, outcomes),) = groups.items()
    assert models_golden.digest(outcomes) == GOLDEN["cases"][group]
    errors = [o for o in outcomes if isinstance(o[1], list)]
    assert errors, "body.mass mutations give errors"
    errors[0][1] = [errors[0][1][0] + "."]  # one character more
    assert models_golden.digest(outcomes) != GOLDEN["cases"][group]


@pytest.mark.parametrize("value", ["x", -1, None])
def test_a_refused_mass_says_where_and_why(value):
    # Independent of the golden file: the wording the README documents.
    from eli_vib.config import loader, models
    from eli_vib.errors import InputError

    text = f"body: {{mass: {json.dumps(value)}, radii_of_gyration: {{x: 1, y: 1, z: 1}}}}\n"
    text += "supports: {symmetric: {a: 1, b: 1, h: 0, stiffness: {x: 1e5, y: 1e5, z: 1e5}}}\n"
    doc = loader.parse_yaml(text, "p.yaml")
    with pytest.raises(InputError) as exc:
        loader.validate(models.PlatformCore, doc)
    want = {
        "x": "p.yaml:1:14: body.mass: must be a number (got 'x')",
        -1: "p.yaml:1:14: body.mass: must be > 0 (got -1)",
        None: "p.yaml:1:14: body.mass: must be a number (got null)",
    }[value]
    assert exc.value.lines == [want]
