"""``python -m foon_cli``: the same as the ``foon`` command."""

import sys

from foon_cli.cli import main

sys.exit(main())
