"""``clt report DIR...``: the paper's tables, t-tests and Figure 5 from results directories."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("report", help="tables, t-tests and Figure 5 from results directories (Markdown, CSV, PNG, xlsx)")
    p.add_argument("dirs", nargs="+", type=Path, metavar="DIR",
                   help="results directory (holding results.sqlite); several are reported side by side")
    p.add_argument("--out", type=Path, help="where to write the report (default: the first DIR/report)")
    p.add_argument("--compare-paper", action="store_true",
                   help="set each table and the figure next to the paper's published numbers, with the difference")
    p.add_argument("--census", action="store_true",
                   help="take the census of every trial world on a mock server and report, per task and map, the "
                        "share of seeds in which the task can be seen (or made from what is seen)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from harness.commands.arguments import writable
    from harness.report.build import FILES, build_report

    out = args.out or (args.dirs[0] if args.dirs[0].is_dir() else args.dirs[0].parent) / "report"
    if args.out or out.parent.is_dir():      # before the work (a missing DIR is reported as such)
        writable(out / FILES["report"], "--out" if args.out else f"--out (default {out})")
    report = build_report(args.dirs, out, compare_paper=args.compare_paper, census=args.census)
    print(f"Table 4: by construal method ({sum(c.trials for c in report.conditions)} trials, "
          f"{len(report.conditions)} condition(s))\n")
    print(report.headline)
    print(f"\nreport written to {report.path('report')}")
    return 0
