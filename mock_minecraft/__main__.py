"""``python -m mock_minecraft --port P``: serve the MalmoEnv protocol until SIGTERM or SIGINT.

Bad options and start-up failures are one line on stderr (``mock_minecraft: error: ...``) with
the exit codes every ``clt`` command uses: 2 a bad option or environment variable, 3 the port
cannot be listened on, 1 an internal error (``--log-level DEBUG`` shows its traceback).
"""

from __future__ import annotations

import argparse
import ipaddress
import logging
import math
import os
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable, Sequence
from typing import NoReturn

from mock_minecraft.clock import FreeClockOptions
from mock_minecraft.mission import schema_path_problem
from mock_minecraft.server import MockServer
from mock_minecraft.simulation import RunOptions

log = logging.getLogger("mock_minecraft")

#: The exit codes of harness.commands.errors (the mock imports nothing from the harness).
EXIT_INTERNAL, EXIT_USAGE, EXIT_NO_GAME = 1, 2, 3


class _OptionError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        raise _OptionError(f"{message} (see {self.prog} --help)")


def _whole(low: int, high: int | None = None) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if value < low or (high is not None and value > high):
            bounds = f"{low}..{high}" if high is not None else f">= {low}"
            raise argparse.ArgumentTypeError(f"{value} is out of range (must be {bounds})")
        return value
    return parse


def _real(what: str, allowed: str, ok: Callable[[float], bool]) -> Callable[[str], float]:
    """An argparse type: a number that ``ok`` accepts (its errors say ``what`` and ``allowed``)."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {what}") from None
        if not (math.isfinite(value) and ok(value)):
            raise argparse.ArgumentTypeError(f"{text!r} must be {allowed}")
        return value
    return parse


_seconds = _real("a number of seconds", "a finite number >= 0", lambda v: v >= 0)
_fraction = _real("a number", "at least 0 and below 1", lambda v: 0.0 <= v < 1.0)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="python -m mock_minecraft",
        description="A MalmoEnv (Malmo 0.37) server that runs missions in a simulated world, stepped or on the "
                    "wall clock (--clock).")
    add_arguments(parser)
    return parser


def add_arguments(parser: argparse.ArgumentParser, log_level_default: str | None = "INFO") -> None:
    """The options, shared with ``clt mock``."""
    parser.add_argument("--port", type=_whole(0, 65535), required=True, help="TCP port; 0 picks a free one")
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    parser.add_argument("--ticks-per-step", type=_whole(1), default=1, metavar="N",
                        help="game ticks each Step advances (default 1)")
    parser.add_argument("--lag", type=_whole(0), default=0, metavar="N",
                        help="FullStats, Grid and FullInventory N ticks old, as Malmo's server-side "
                             "observations lag (NearbyEntities stays current; default 0)")
    parser.add_argument("--realtime", action="store_true",
                        help="pace ticks at the mission's MsPerTick instead of running flat out")
    parser.add_argument("--clock", choices=("stepped", "free"), default="stepped",
                        help="stepped (default): the world moves one Step at a time (--ticks-per-step); free: "
                             "it ticks on the wall clock at the mission's MsPerTick, as a real client does, "
                             "and a Step returns the latest observation")
    parser.add_argument("--start-delay", type=_seconds, default=0.0, metavar="S",
                        help="free clock: a mission's first frame comes S seconds after its MissionInit, and a "
                             "MissionInit within S/2 s of the last mission's end is refused (default 0)")
    parser.add_argument("--tick-jitter", type=_fraction, default=0.0, metavar="F",
                        help="free clock: each tick lasts MsPerTick x (1 + u), u uniform in [-F, F] (default 0)")
    parser.add_argument("--no-step-wait", dest="step_waits", action="store_false",
                        help="free clock: a Step with no new tick answers at once with no observation, instead "
                             "of waiting (up to 3 s) for the next tick as Malmo's does")
    parser.add_argument("--strict", action="store_true",
                        help="refuse (started flag 0) a mission with anything the mock does not simulate "
                             "(a MazeDecorator, DrawEntity, a default world...), naming it; by default such a "
                             "mission runs with a WARNING, in a world unlike Malmo's")
    parser.add_argument("--spin-us", type=_whole(0), default=200, metavar="US",
                        help="poll this long for a client's next request before sleeping, which saves "
                             "the wake-up of an idle CPU (default 200; 0 = never poll)")
    parser.add_argument("--hello-timeout", type=_seconds, default=30.0, metavar="S",
                        help="close a connection that has not sent its hello within S seconds "
                             "(default 30; 0 = wait for ever)")
    parser.add_argument("--log-level", default=log_level_default if log_level_default else argparse.SUPPRESS,
                        type=str.upper, choices=("DEBUG", "INFO", "WARNING", "ERROR"),
                        help="logging threshold (default INFO); DEBUG also shows tracebacks")
    parser.add_argument("--parent-pid", type=_whole(1), metavar="PID",
                        help="stop serving once process PID (the program that started this server) has ended; "
                             "the harness passes its own pid, so no mock outlives it")
    parser.add_argument("--error-prefix", default="mock_minecraft", help=argparse.SUPPRESS)


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except _OptionError as exc:
        print(f"mock_minecraft: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    try:
        return _serve(args)
    except Exception as exc:  # noqa: BLE001 - one line, as every command reports
        if args.log_level == "DEBUG":
            traceback.print_exception(exc, file=sys.stderr)
        print(f"{args.error_prefix}: error: internal error: {type(exc).__name__}: {exc}"
              + ("" if args.log_level == "DEBUG" else "; rerun with --log-level DEBUG for the traceback"),
              file=sys.stderr)
        return EXIT_INTERNAL


def _serve(args: argparse.Namespace) -> int:
    problem = schema_path_problem()
    if problem:
        print(f"{args.error_prefix}: error: {problem}", file=sys.stderr)
        return EXIT_USAGE
    logging.basicConfig(level=args.log_level, stream=sys.stderr,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    free = FreeClockOptions(args.start_delay, args.tick_jitter, args.step_waits) if args.clock == "free" else None
    options = RunOptions(ticks_per_step=args.ticks_per_step, lag=args.lag, realtime=args.realtime,
                         spin_us=args.spin_us, hello_timeout=args.hello_timeout, strict=args.strict,
                         free_clock=free)
    received: list[str] = []
    server: MockServer | None = None

    def stop(signum: int, _frame: object) -> None:
        # Never raise here: the handler runs wherever the main thread happens to be, and an
        # exception raised inside logging (the "listening on" line) would be swallowed by it.
        received.append(signal.Signals(signum).name)
        if server is not None:
            server.request_stop()

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    try:
        server = MockServer(args.host, args.port, options)
    except OSError as exc:
        print(f"{args.error_prefix}: error: --host {args.host} --port {args.port}: cannot listen there: "
              f"{exc.strerror or exc}; choose another --host or --port (--port 0 picks a free one)", file=sys.stderr)
        return EXIT_NO_GAME
    if received:
        server.request_stop()
    if not _is_loopback(args.host):
        log.warning("--host %s: listening beyond this machine's loopback interface; the MalmoEnv protocol has no "
                    "authentication, so anyone who can reach port %d can run missions here", args.host, server.port)
    if args.parent_pid is not None:
        _stop_with_parent(args.parent_pid, server.request_stop)
    try:
        server.serve_forever()
    finally:
        if received:
            log.info("%s received: shutting down", received[0])
        server.stop()
    return 0


def _is_loopback(host: str) -> bool:
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return host == "localhost"


def _stop_with_parent(pid: int, stop: Callable[[], object], every_s: float = 0.5) -> None:
    """Call ``stop`` (from a daemon thread) once process ``pid`` is no longer this one's parent."""
    def watch() -> None:
        while os.getppid() == pid:
            time.sleep(every_s)
        log.info("process %d, which started this server, is gone: shutting down", pid)
        stop()

    threading.Thread(target=watch, name="parent-watch", daemon=True).start()


if __name__ == "__main__":
    sys.exit(main())
