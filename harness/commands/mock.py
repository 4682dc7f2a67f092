"""``clt mock ...``: run the mock Minecraft (MalmoEnv) server.

The mock is a separate program (``python -m mock_minecraft``) that imports nothing from the
harness; this command only replaces the current process with it, passing the options through.
"""

from __future__ import annotations

import argparse
import os
import sys


def register(sub: argparse._SubParsersAction) -> None:
    from mock_minecraft.__main__ import add_arguments

    p = sub.add_parser("mock", help="serve the MalmoEnv protocol from a simulated world (mock_minecraft)")
    add_arguments(p, log_level_default=None)
    p.set_defaults(func=run)


def command_line(args: argparse.Namespace) -> list[str]:
    """The ``python -m mock_minecraft`` command line for these options."""
    argv = [sys.executable, "-m", "mock_minecraft", "--port", str(args.port), "--host", args.host,
            "--ticks-per-step", str(args.ticks_per_step), "--lag", str(args.lag),
            "--clock", args.clock, "--start-delay", repr(args.start_delay), "--tick-jitter", repr(args.tick_jitter),
            "--spin-us", str(args.spin_us), "--hello-timeout", str(args.hello_timeout),
            "--log-level", args.log_level, "--error-prefix", "clt"]
    argv += [flag for flag, on in (("--realtime", args.realtime), ("--strict", args.strict)) if on]
    if args.parent_pid is not None:
        argv += ["--parent-pid", str(args.parent_pid)]
    return argv


def run(args: argparse.Namespace) -> int:
    argv = command_line(args)
    os.execv(argv[0], argv)
    return 1  # pragma: no cover - execv does not return
