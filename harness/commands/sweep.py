"""``clt sweep``: the config's whole grid, resumable, into a results directory."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from harness.commands.arguments import add_game_options, add_set_option, positive_int


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sweep", help="run the config's grid of trials (resumable) into a results store",
                       description="Run every trial of the config's grid (tasks x maps x construals x seeds) not "
                                   "yet stored, with parallel workers, each with its own backend. Re-run the same "
                                   "command to resume after a crash.")
    p.add_argument("--config", type=Path, required=True)
    add_game_options(p)
    p.add_argument("--workers", type=positive_int, help="override experiment.workers")
    p.add_argument("--executor", choices=("local", "ray"), help="override experiment.executor")
    p.add_argument("--out", type=Path, help="results directory (default experiment.out)")
    p.add_argument("--record", choices=("none", "trials", "failures"),
                   help="override experiment.record: keep every trial's game traffic, only failed ones', or none "
                        "(default: trials on malmo, none on the mock)")
    add_set_option(p)
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from harness.commands.arguments import configured, writable
    from harness.config import with_overrides
    from harness.experiment.store import FILE_NAME
    from harness.experiment.sweep import run_sweep
    from harness.processes import interrupted

    cfg = configured(args)
    if args.record:
        cfg = with_overrides(cfg, experiment={"record": args.record})
    out = args.out or cfg.experiment.out
    writable(out / FILE_NAME, "--out")
    bar = None if args.no_progress else _Progress()

    def starting(summary) -> None:
        print(f"sweep {cfg.name}: {cfg.source} -> {out}: {summary.total} trials, {summary.skipped} already "
              f"stored; {cfg.backend.kind} backend, {cfg.agent.motion} motion", flush=True)
        if summary.workers:
            print(f"starting {summary.workers} {args.executor or cfg.experiment.executor} worker(s) (each loads the "
                  f"town and its knowledge before its first trial)", flush=True)
            if bar is not None:
                bar.start(summary)

    try:
        summary = run_sweep(cfg, out, workers=args.workers, executor=args.executor, progress=bar, on_start=starting)
    except KeyboardInterrupt as exc:
        raise interrupted(exc).with_hint(f"the finished trials are stored in {out / FILE_NAME}: run the same "
                                         "command again to resume") from None
    finally:
        if bar is not None:
            bar.close()
    rate = summary.done / summary.wall_s if summary.wall_s > 0 else 0.0
    print(f"{summary.done} trial(s) run ({summary.succeeded} succeeded), {summary.skipped} already stored, "
          f"{summary.errors} error(s); {summary.wall_s:.1f} s wall, {rate:.2f} trials/s; store {out / FILE_NAME}")
    if summary.nodes:
        print(f"on {len(summary.nodes)} Ray node(s): "
              + ", ".join(f"{node[:12]} {n}" for node, n in summary.nodes.most_common()))
    return 1 if summary.errors else 0


class _Progress:
    """tqdm on stderr: trials done of total, successes so far, rate and ETA; shown from the start."""

    def __init__(self):
        self.bar = None

    def start(self, summary) -> None:
        from tqdm import tqdm

        self.bar = tqdm(total=summary.total, initial=summary.skipped, unit="trial", file=sys.stderr,
                        dynamic_ncols=True, smoothing=0.05, mininterval=1.0)

    def __call__(self, summary) -> None:
        if self.bar is None:
            self.start(summary)
        self.bar.update(1)
        self.bar.set_postfix(success=f"{summary.succeeded}/{summary.done}", errors=summary.errors, refresh=False)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None
