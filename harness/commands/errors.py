"""One error convention for every command: one line on stderr and a documented exit code.

Every failure a user can cause or meet is reported as a single line,

    clt: error: <the file, key or flag and its value: what is wrong>; <what to do>

and the process exits with one of the codes below, the same for every command. A traceback is
printed only with ``--log-level DEBUG``.

A new ``clt`` command gets all of this by being a module ``harness/commands/NAME.py`` with
``register(subparsers)`` (``p = subparsers.add_parser(...)``, ``p.set_defaults(func=run)``), named in
:data:`harness.cli.COMMANDS`: its parser then turns argparse errors into the one line, takes
``--log-level`` anywhere, and whatever ``run(args)`` raises is reported here. ``run`` raises the
harness's own errors (:class:`~harness.config.ConfigError` naming the flag for bad values, DataError,
MissionError, ...: see ``_KNOWN``), or :class:`CommandError` with an exit code; an error type of
its own is listed with :func:`register`. :func:`run_main` gives a ``python -m`` entry point or a
script the same behaviour.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import re
import sys
import threading
import traceback
from collections.abc import Callable, Sequence
from contextlib import nullcontext
from typing import NoReturn

from harness.processes import interrupted, stop_signals

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_USAGE = 2
EXIT_NO_GAME = 3
EXIT_DATA = 4
EXIT_NOT_REACHED = 5
EXIT_INTERRUPTED = 130     # SIGINT; SIGTERM and SIGHUP exit 128 + their number likewise

EXIT_CODES_HELP = """\
exit codes (the same for every command):
  0    success
  1    internal error: a bug; rerun with --log-level DEBUG for the traceback
  2    usage or configuration: a flag, a config file, an environment variable or a path given is wrong
  3    no game or no connection: no MalmoEnv service answers (or the peer is not one), a mission
       was refused or broke, a download or the ConceptNet API cannot be reached
  4    data: a data file's content is wrong or missing (the authors' xlsx files, Malmo's schemas,
       a mission file, word vectors, caches)
  5    the command ran but did not reach its goal (clt walk: the location; clt replay: the game
       diverged from the record); its output says why
  130  interrupted by SIGINT (Ctrl-C); 143 by SIGTERM, 129 by SIGHUP (the terminal closed): the
       command cleaned up first (mock servers and workers stopped, finished trials stored) and
       says so in one line
errors are one line on stderr: PROG: error: ...; --log-level may come before or after the command"""

LOG_LEVELS = ("DEBUG", "INFO", "WARNING", "ERROR")


class CommandError(Exception):
    """A failure a command reports as one line, with its exit code."""

    exit_code = EXIT_INTERNAL

    def __init__(self, message: str, exit_code: int | None = None):
        super().__init__(message)
        if exit_code is not None:
            self.exit_code = exit_code


class UsageError(CommandError):
    """A bad flag or argument (argparse's errors become this)."""

    exit_code = EXIT_USAGE


#: The harness's error types and their exit codes ("module:Class"; imported when an error is
#: classified, so that a fast command does not pay for importing every package). The most
#: specific class of an exception's MRO that is listed here decides.
_KNOWN: dict[str, int] = {
    "harness.config:ConfigError": EXIT_USAGE,
    "clt_world.files:DataError": EXIT_DATA,
    "harness.experiment.store:StoreInUse": EXIT_USAGE,
    "clt_world.malmo_types:SchemaPathError": EXIT_USAGE,
    "clt_world.astar:Unreachable": EXIT_DATA,
    "mission_xml.validate:MissionInvalid": EXIT_DATA,
    "mission_xml.settings:MissionSettingsError": EXIT_USAGE,
    "harness.knowledge.vectors:VectorSourceError": EXIT_DATA,
    "harness.knowledge.dump:DumpError": EXIT_DATA,
    "harness.knowledge.download:DownloadError": EXIT_DATA,
    "harness.knowledge.download:DownloadUnavailable": EXIT_NO_GAME,
    "harness.knowledge.conceptnet_api:ConceptNetError": EXIT_NO_GAME,
    "harness.knowledge.conceptnet_api:OfflineMiss": EXIT_DATA,
    "harness.malmo.client:MalmoUnavailable": EXIT_NO_GAME,
    "harness.malmo.client:MissionError": EXIT_NO_GAME,
    "harness.malmo.protocol:ProtocolError": EXIT_NO_GAME,
}


def register(error_type: type[BaseException] | str, exit_code: int) -> None:
    """Report ``error_type`` (a class or ``"module:Class"``) as one line with ``exit_code``."""
    if isinstance(error_type, type):
        error_type = f"{error_type.__module__}:{error_type.__qualname__}"
    _KNOWN[error_type] = exit_code


def exit_code_of(exc: BaseException) -> int | None:
    """The exit code of a known error, None for anything else (a bug)."""
    if isinstance(exc, CommandError):
        return exc.exit_code
    names = {f"{c.__module__}:{c.__qualname__}": c for c in type(exc).__mro__}
    for name in names:
        if name in _KNOWN:
            return _KNOWN[name]
    return None


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one :class:`UsageError` line, not usage text and exit."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{message} (see {self.prog} --help)")


def add_log_level(parser: argparse.ArgumentParser, default: str | None = "INFO") -> None:
    """``--log-level`` on ``parser`` and on every subcommand below it, so it may come before or
    after the subcommand (below the top it has no default: the last one given wins)."""
    if "--log-level" not in parser._option_string_actions:
        parser.add_argument("--log-level", default=default if default else argparse.SUPPRESS, choices=LOG_LEVELS,
                            type=str.upper, help="logging threshold (default INFO); DEBUG also shows tracebacks")
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for child in action.choices.values():
                add_log_level(child, None)


def report(prog: str, exc: BaseException, debug: bool) -> int:
    """Print ``exc`` as the one error line (after its traceback when ``debug``); its exit code."""
    if debug:
        traceback.print_exception(exc, file=sys.stderr)
    code = exit_code_of(exc)
    if code is None:
        hint = "" if debug else "; rerun with --log-level DEBUG for the traceback"
        message = f"internal error: {type(exc).__name__}: {exc}{hint}"
        code = EXIT_INTERNAL
    else:
        message = str(exc)
    print(f"{prog}: error: {one_line(message)}", file=sys.stderr)
    return code


def one_line(message: str) -> str:
    """``message`` on one line: its line breaks (and the indentation after them) become one space;
    every other character, spaces inside a quoted value included, is shown as it is."""
    return re.sub(r"\s*[\r\n]+\s*", " ", message.strip())


def run_main(prog: str, parser: argparse.ArgumentParser, argv: Sequence[str] | None,
             run: Callable[[argparse.Namespace], int | None] | None = None) -> int:
    """Parse ``argv``, set up logging, run ``run(args)`` (else ``args.func(args)``) and turn every
    failure into one line and an exit code."""
    try:
        args = parser.parse_args(argv)
    except UsageError as exc:
        return report(prog, exc, debug=False)
    level = getattr(args, "log_level", "INFO")
    logging.basicConfig(level=level, stream=sys.stderr, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    signals = stop_signals() if threading.current_thread() is threading.main_thread() else nullcontext()
    try:
        with signals:
            return int((run or args.func)(args) or 0)
    except KeyboardInterrupt as exc:
        stop = interrupted(exc)
        print(f"{prog}: interrupted by {stop.name}{'; ' + stop.hint if stop.hint else ''}", file=sys.stderr)
        return stop.exit_code
    except BrokenPipeError:
        # the reader of stdout went away (``clt show ... | head``): nothing more to say to anyone
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except Exception as exc:  # noqa: BLE001 - every failure becomes one line and an exit code
        return report(prog, exc, debug=level == "DEBUG")


def known_type(name: str) -> type[BaseException] | None:
    """The class a ``"module:Class"`` entry names (for tests and documentation)."""
    module, _, cls = name.partition(":")
    return getattr(importlib.import_module(module), cls, None)
