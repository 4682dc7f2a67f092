"""``python -m mock_minecraft --port P``: serve the MalmoEnv protocol until SIGTERM or SIGINT."""

from __future__ import annotations

import argparse
import logging
import signal
import sys
from collections.abc import Sequence

from mock_minecraft.server import MockServer
from mock_minecraft.simulation import RunOptions

log = logging.getLogger("mock_minecraft")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m mock_minecraft",
        description="A MalmoEnv (Malmo 0.37) server that runs missions in a simulated, stepped world.")
    add_arguments(parser)
    return parser


def add_arguments(parser: argparse.ArgumentParser, log_level_default: str | None = "INFO") -> None:
    """The options, shared with ``clt mock``."""
    parser.add_argument("--port", type=int, required=True, help="TCP port; 0 picks a free one")
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    parser.add_argument("--ticks-per-step", type=int, default=1, metavar="N",
                        help="game ticks each Step advances (default 1)")
    parser.add_argument("--lag", type=int, default=0, metavar="N",
                        help="FullStats, Grid and FullInventory N ticks old, as Malmo's server-side "
                             "observations lag (NearbyEntities stays current; default 0)")
    parser.add_argument("--realtime", action="store_true",
                        help="pace ticks at the mission's MsPerTick instead of running flat out")
    parser.add_argument("--spin-us", type=int, default=200, metavar="US",
                        help="poll this long for a client's next request before sleeping, which saves "
                             "the wake-up of an idle CPU (default 200; 0 = never poll)")
    parser.add_argument("--hello-timeout", type=float, default=30.0, metavar="S",
                        help="close a connection that has not sent its hello within S seconds "
                             "(default 30; 0 = wait for ever)")
    parser.add_argument("--log-level", default=log_level_default if log_level_default else argparse.SUPPRESS,
                        choices=("DEBUG", "INFO", "WARNING", "ERROR"), help="logging threshold (default INFO)")


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.ticks_per_step < 1 or args.lag < 0 or not args.hello_timeout >= 0:
        print("mock_minecraft: --ticks-per-step must be >= 1, --lag >= 0 and --hello-timeout >= 0",
              file=sys.stderr)
        return 2
    logging.basicConfig(level=args.log_level, stream=sys.stderr,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    options = RunOptions(ticks_per_step=args.ticks_per_step, lag=args.lag, realtime=args.realtime,
                         spin_us=max(args.spin_us, 0), hello_timeout=args.hello_timeout)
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
        log.error("cannot listen on %s:%d: %s", args.host, args.port, exc)
        return 1
    if received:
        server.request_stop()
    try:
        server.serve_forever()
    finally:
        if received:
            log.info("%s received: shutting down", received[0])
        server.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
