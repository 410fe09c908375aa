"""``python -m foon_cli``: the same as the ``foon`` command."""

from foon_cli.cli import entry

entry()
