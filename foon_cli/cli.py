"""The ``foon`` command line: one dispatcher, one module per subcommand.

Each module in :data:`COMMANDS` has ``register(subparsers)``, which adds its parser and sets ``func``
(``args -> int`` exit code). A command parses its arguments, makes one call into the public API
(:mod:`foon`, :mod:`executor`) and prints. Only the command being run is imported (every one for
``--help``), so ``foon info`` does not load the simulator. Exit codes: 0 ok, 1 unreachable / check
failed / different, 2 bad input (one line on stderr, no traceback), 130 interrupted (Ctrl-C), 143
terminated (SIGTERM: ``timeout``, ``kill``, a job scheduler cancelling it).
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
from typing import NoReturn

from foon import __version__
from foon.errors import FoonError
from foon_cli.common import one_line

# Commands whose work is complete when they return (no recorder, pool or child process finishing at
# exit): their process ends without the interpreter freeing everything it loaded object by object.
# That teardown was 40 ms of a 170 ms course ``retrieve`` and about 1 s at 1M units
# (benchmarks/bench_startup.py); ``run``, ``demo``, ``sweep`` and the offline tools exit normally.
QUICK_EXIT = frozenset({"info", "retrieve", "check"})
# Commands that record end the same way when they fail with a bad input or a write error (exit 2):
# nothing of theirs is left to finish, and after a full disk killed rerun-sdk's file writer, its
# clean-up at interpreter exit would wait for that writer for ever.
QUICK_EXIT_ON_ERROR = frozenset({"run", "demo"})
# Commands for which SIGTERM is handled as Ctrl-C is: the run's partial files are kept as
# ``<out>.partial/`` and its lock and temporary directory removed, instead of the process dying with
# them left beside the output until the next run into it. (``sweep`` is left to its pool, whose
# workers are ended with SIGTERM; ``view`` stops its viewer on SIGTERM itself.)
TERM_AS_INTERRUPT = frozenset({"run", "demo"})


class Terminated(KeyboardInterrupt):
    """SIGTERM arrived: handled as an interrupt, reported as ``terminated``, exit 143."""


def _raise_terminated(signum: int, frame: object) -> None:
    raise Terminated()


# command name -> the module that registers it, in the order ``foon --help`` lists them
COMMANDS: dict[str, str] = {
    "info": "foon_cli.info",
    "retrieve": "foon_cli.retrieve",
    "check": "foon_cli.check",
    "run": "foon_cli.run",
    "demo": "foon_cli.demo",
    "replay": "foon_cli.replay",
    "view": "foon_cli.view",
    "diff": "foon_cli.diff",
    "audit": "foon_cli.audit",
    "regress": "foon_cli.regress",
    "sweep": "foon_cli.sweep",
}


# One scheme for every command: the metavar of an option by what it takes, and the short flags
METAVARS = {
    "kitchen": "FILE",
    "goals": "FILE",
    "motions": "FILE",
    "utensils": "FILE",
    "goal": "GOAL",
    "out": "PATH",
    "seed": "N",
    "max_retries": "N",
    "max_replans": "N",
    "workers": "N",
    "top": "N",
    "tolerance": "TOL",
    "baseline": "DIR",
    "methods": "LIST",
    "address": "HOST:PORT",
    "speed": "X",
}
SHORT_FLAGS = {"kitchen": "-k", "goal": "-g", "method": "-m", "semantics": "-s", "out": "-o"}


class PlainHelp(argparse.HelpFormatter):
    """Help in plain text (no reST ``markup``), every default shown."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = (action.help or "").replace("``", "")
        shown = action.default not in (None, False, [], (), argparse.SUPPRESS)
        if shown and "default" not in text and action.option_strings:
            text += " (default: %(default)s)"
        return text


def uniform_options(p: argparse.ArgumentParser) -> None:
    """Give ``p`` (a command's parser) the shared metavars, short flags and plain help."""
    p.formatter_class = PlainHelp
    if p.description:
        p.description = p.description.replace("``", "")
    for action in p._actions:  # argparse has no public walk over a parser's options
        if not action.option_strings or action.nargs == 0:
            continue
        if action.dest in METAVARS and action.choices is None:
            action.metavar = METAVARS[action.dest]
        short = SHORT_FLAGS.get(action.dest)
        if short and short not in p._option_string_actions:
            action.option_strings.append(short)
            p._option_string_actions[short] = action
        action.option_strings.sort(key=lambda o: o.startswith("--"))  # the short form first
        if not action.help and action.default not in (None, False, argparse.SUPPRESS):
            action.help = "default: %(default)s"  # argparse shows nothing for an option without help
    for sub in getattr(p, "modes", {}).values():
        uniform_options(sub)


class OneLineParser(argparse.ArgumentParser):
    """Usage errors as one line on stderr (``foon: error: …``, exit 2), like every other bad input."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"foon: error: {one_line(self.prog)}: {one_line(message)} (see --help)\n")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The parser with every command, or with just ``only`` (the one a command line names)."""
    p = OneLineParser(
        prog="foon",
        description="Retrieve FOON task trees, run them in headless MuJoCo, record and audit the runs.",
    )
    p.add_argument("--version", action="version", version=f"foon {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    for name, module in COMMANDS.items():
        if only is None or name == only:
            importlib.import_module(module).register(sub)
            uniform_options(sub.choices[name])
    return p


def _command_of(argv: list[str]) -> str | None:
    first = next((a for a in argv if not a.startswith("-")), None)
    return first if first in COMMANDS else None


def main(argv: list[str] | None = None) -> int:
    # rerun-sdk logs its own failures on stderr (several lines, colour codes); they surface here as
    # one-line errors instead. RUST_LOG set by the user wins.
    os.environ.setdefault("RUST_LOG", "off")
    args_list = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(_command_of(args_list))
    try:
        args = parser.parse_args(args_list)
    except FoonError as e:  # a flag's value out of its bounds (see foon_cli.common.bounded_int)
        print(f"foon: error: {one_line(e.flag_message())}", file=sys.stderr)
        return 2
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    if _command_of(args_list) in TERM_AS_INTERRUPT and signal.getsignal(signal.SIGTERM) == signal.SIG_DFL:
        signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        return int(args.func(args) or 0)
    except BrokenPipeError:
        return 0
    except FoonError as e:  # the API's field named as its flag, once
        print(f"foon: error: {one_line(e.flag_message())}", file=sys.stderr)
        return 2
    except OSError as e:  # a file system refusal (permissions, a full disk, a path that is a file)
        print(f"foon: error: {one_line(e.filename or '')}: {one_line(e.strerror or e)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as e:  # its message, when it has one, says what was kept where
        word, code = ("terminated", 143) if _terminated(e) else ("interrupted", 130)
        print(f"foon: {word}: {one_line(e)}" if str(e) else f"foon: {word}", file=sys.stderr)
        return code


def _terminated(e: BaseException | None) -> bool:
    """Whether this interrupt is, or was raised while handling, a SIGTERM."""
    while e is not None:
        if isinstance(e, Terminated):
            return True
        e = e.__context__
    return False


def entry() -> NoReturn:
    """The ``foon`` command and ``python -m foon_cli``: :func:`main`, then the exit (see
    :data:`QUICK_EXIT` and :data:`QUICK_EXIT_ON_ERROR`)."""
    code = main()
    command = _command_of(sys.argv[1:])
    if command in QUICK_EXIT or (code == 2 and command in QUICK_EXIT_ON_ERROR):
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        except BrokenPipeError:  # the reader went away: what was printed is all it wanted
            pass
        os._exit(code)
    sys.exit(code)


if __name__ == "__main__":
    entry()
