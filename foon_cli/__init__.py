"""The ``foon`` command line over the public APIs of :mod:`foon` and :mod:`executor`."""

from foon_cli.cli import COMMANDS, main

__all__ = ["COMMANDS", "main"]
