"""``clt show RECORD``: a trial drawn from its record alone (text timeline, optional picture)."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("show", help="a recorded trial: timeline of plans and findings, and a picture",
                       description="Print a recorded trial's plans, searches, sightings and ends; with --png, "
                                   "draw its paths over the town.")
    p.add_argument("record", type=Path, help="a trial record (.jsonl.gz)")
    p.add_argument("--png", type=Path, metavar="FILE", help="draw the paths, locations and findings here")
    p.add_argument("--run", type=int, metavar="N", help="only plan run N (1-based)")
    p.add_argument("--partial", action="store_true",
                   help="show an incomplete record (a crashed trial) up to its last complete line")
    p.add_argument("--config", type=Path, help="config whose data.clt_dir holds the town (default: CLT_DATA)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from harness.commands.arguments import writable
    from harness.commands.records import open_record
    from harness.config import Config, ConfigError, load_config
    from harness.report.record_view import plot_record, timeline

    if args.png:
        writable(args.png, "--png")
    record = open_record(args.record, args.partial)
    if args.run is not None and not 1 <= args.run <= len(record.runs()):
        raise ConfigError(f"--run: {args.run} is not a plan run of {args.record} (it has {len(record.runs())})")
    for line in timeline(record, args.run):
        print(line)
    if args.png:
        from clt_world import load_world

        cfg = load_config(args.config) if args.config else Config()
        plot_record(load_world(cfg.clt_dir, cfg.data.verify_checksums), record, args.png, args.run)
        print(f"wrote {args.png}")
    return 0
