"""``python -m eli_vib.cli``: the command line."""

import sys

from eli_vib.cli import main

sys.exit(main())
