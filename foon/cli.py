"""The ``foon`` command line: one dispatcher, one module per subcommand.

Each module in :data:`COMMANDS` has ``register(subparsers)``, which adds its parser and sets
``func`` (``args -> int`` exit code). Modules import heavy dependencies (MuJoCo, Rerun) inside
their ``func`` only, so ``foon info`` stays fast. Exit codes: 0 ok, 1 unreachable / check failed /
different, 2 bad input (one line on stderr, no traceback).
"""

from __future__ import annotations

import argparse
import importlib
import sys

from foon import __version__
from foon.errors import FoonError

COMMANDS: tuple[str, ...] = (
    "executor.commands.diff",
    "executor.commands.audit",
    "executor.commands.replay",
    "executor.commands.regress",
    "foon.commands.info",
    "foon.commands.retrieve",
    "foon.commands.check",
    "executor.commands.run",
    "executor.commands.demo",
)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="foon",
        description="Retrieve FOON task trees, run them in headless MuJoCo, record and audit the runs.",
    )
    p.add_argument("--version", action="version", version=f"foon {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(name).register(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except FoonError as e:
        print(f"foon: error: {e}", file=sys.stderr)
        return 2
    except (IsADirectoryError, NotADirectoryError, FileNotFoundError, PermissionError) as e:
        print(f"foon: error: {e.filename}: {e.strerror}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("foon: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
