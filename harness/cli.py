"""The ``clt`` command line (also ``python -m harness``).

Each subcommand lives in its own module under :mod:`harness.commands` with a
``register(subparsers)`` function; this module only wires them up, sets up logging and turns
the harness's own errors into one clear line on stderr and a non-zero exit.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
from collections.abc import Sequence

from harness import __version__

#: Subcommand modules, in the order ``clt --help`` lists them.
COMMANDS = ("data", "mission", "mock", "walk", "trial", "sweep", "report", "replay", "show")

log = logging.getLogger("harness")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="clt", description="Construal Level Theory planning harness (Minecraft/Malmo and mock).")
    parser.add_argument("--version", action="version", version=f"clt {__version__}")
    parser.add_argument("--log-level", default="INFO", choices=("DEBUG", "INFO", "WARNING", "ERROR"),
                        help="logging threshold (default INFO)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        importlib.import_module(f"harness.commands.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    from harness.config import ConfigError
    from harness.malmo.client import MalmoUnavailable, MissionError
    from harness.malmo.protocol import ProtocolError
    from harness.world import DataError
    from mission_xml.validate import MissionInvalid

    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=args.log_level, stream=sys.stderr,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    try:
        return int(args.func(args) or 0)
    except (ConfigError, DataError, MissionInvalid) as exc:
        print(f"clt: error: {exc}", file=sys.stderr)
        return 2
    except (MalmoUnavailable, MissionError, ProtocolError) as exc:
        print(f"clt: error: {exc}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("clt: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
