"""The ``clt`` command line (also ``python -m harness``).

Each subcommand lives in its own module under :mod:`harness.commands` with a
``register(subparsers)`` function; this module only wires them up. Errors, exit codes and
``--log-level`` follow the one convention of :mod:`harness.commands.errors`.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from harness import __version__
from harness.commands.errors import EXIT_CODES_HELP, OneLineParser, add_log_level, run_main

#: Subcommand modules, in the order ``clt --help`` lists them.
COMMANDS = ("data", "mission", "map", "mock", "walk", "trial", "sweep", "report", "replay", "show")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="clt", description="Construal Level Theory planning harness (Minecraft/Malmo and mock).",
        epilog=EXIT_CODES_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"clt {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        importlib.import_module(f"harness.commands.{name}").register(sub)
    add_log_level(parser)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    return run_main("clt", build_parser(), argv)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
