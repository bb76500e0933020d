"""config.lean: pydantic loads no ``secrets`` (hmac, OpenSSL, random) until something uses it."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _run(code: str) -> dict[str, object]:
    # A fresh interpreter, plugins off as the command line runs pydantic.
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
        env={**os.environ, "PYDANTIC_DISABLE_PLUGINS": "__all__"},
    ).stdout
    return json.loads(out)


def test_a_platform_is_validated_without_loading_secrets():
    got = _run(
        "import json, sys\n"
        "from eli_vib.config import build\n"
        "build.read_platform('configs/eli-np-platform.yaml', full=True)\n"
        "print(json.dumps(sorted(m for m in ('hmac', '_hashlib', 'random')"
        " if m in sys.modules)))\n"
    )
    assert got == []


def test_secrets_works_after_it_was_spared():
    got = _run(
        "import json, sys\n"
        "from eli_vib.config import loader, models\n"
        "stand_in = sys.modules['secrets']\n"
        "import secrets\n"
        "before = {'hmac': 'hmac' in sys.modules, 'stand_in': secrets is stand_in}\n"
        "token = secrets.token_hex(8)\n"  # the first use loads the real module
        "from pydantic import SecretStr\n"
        "print(json.dumps({\n"
        "  'before': before,\n"
        "  'token': len(token),\n"
        "  'real': sys.modules['secrets'].__file__ == secrets.__file__,\n"
        "  'real_in_modules': sys.modules['secrets'] is not stand_in,\n"
        "  'same': secrets.compare_digest(b'ab', b'ab'),\n"
        "  'differ': secrets.compare_digest(b'ab', b'ac'),\n"
        "  'secret_eq': SecretStr('x') == SecretStr('x'),\n"
        "  'secret_ne': SecretStr('x') == SecretStr('y'),\n"
        "}))\n"
    )
    assert got == {
        "before": {"hmac": False, "stand_in": True},
        "token": 16,
        "real": True,
        "real_in_modules": True,
        "same": True,
        "differ": False,
        "secret_eq": True,
        "secret_ne": False,
    }


def test_a_secrets_loaded_before_is_left_alone():
    got = _run(
        "import json, sys, secrets\n"
        "real = sys.modules['secrets']\n"
        "from eli_vib.config import loader, models\n"
        "print(json.dumps(sys.modules['secrets'] is real and secrets is real))\n"
    )
    assert got is True
