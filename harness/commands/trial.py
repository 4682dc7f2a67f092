"""``clt trial``: one trial end to end; its row as JSON on stdout, ``-v`` narrates on stderr."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from harness.commands.arguments import add_game_options, add_registered, add_set_option
from harness.registry import CONSTRUAL_METHODS, MAPS


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("trial", help="run one trial (plan, act, learn, re-plan) and print its row as JSON",
                       description="Run one trial of the experiment: construe, plan, run plans in missions, learn "
                                   "from what is seen and re-plan, until the task item is found or trial.max_plans "
                                   "plan runs. The trial row goes to stdout as JSON.")
    p.add_argument("--config", type=Path, required=True)
    p.add_argument("--task", required=True, help="the task item (a truth.xlsx id_item)")
    add_registered(p, "--construal", CONSTRUAL_METHODS, "the construal method", required=True)
    add_registered(p, "--map", MAPS, "the map complexity", required=True)
    p.add_argument("--seed", type=int, required=True, help="the trial seed (an integer)")
    add_game_options(p)
    add_set_option(p)
    p.add_argument("-v", "--verbose", action="store_true", help="narrate the planning and the runs on stderr")
    p.add_argument("--png", type=Path, help="draw the trial over the town: paths, locations searched, items found")
    p.add_argument("--record", type=Path, metavar="FILE",
                   help="record the trial's game traffic to FILE (.jsonl.gz) for clt show and clt replay")
    p.set_defaults(func=run)


class Narrator:
    """``-v``: each planning session's levels, depths and top plans, then what each run found."""

    def __init__(self, out=sys.stderr, top: int = 5):
        self.out, self.top = out, top

    def say(self, text: str) -> None:
        print(text, file=self.out, flush=True)

    def planned(self, number, session, chosen: Sequence) -> None:
        self.say(f"planning session {number}")
        if session is None:
            self.say(f"  no plan: searching {chosen[0].visits[0][0]} for the task item (a no-plan run)")
            return
        for d in session.depths:
            note = " (cap reached)" if d.capped else " (the rest score too low to run)" if d.below_bar else ""
            if d.unpredicted:
                what = f"no plan: {', '.join(d.unpredicted)} predicted nowhere"
            elif d.below_bar and not d.plans:
                what = "skipped: none of its plans could score high enough to run"
            else:
                what = f"{d.plans} plan(s){note}"
            replaced = ""
            if d.expanded:
                whose = "its" if len(d.expanded) == 1 else "their"
                replaced = f" ({', '.join(d.expanded)} predicted nowhere: replaced by {whose} ingredients)"
            self.say(f"  level {d.level} depth {d.depth}: needs {', '.join(d.needed)}{replaced} -> {what}")
        self.say(f"  {len(session.ranked)} distinct plan(s); top:")
        for plan in session.ranked[:self.top]:
            self.say(f"    {plan.score:.3f}  (level {plan.level}, depth {plan.depth})  {plan.describe()}")
        self.say(f"  running {len(chosen)}")

    def ran(self, entry, result) -> None:
        self.say(f"  run {entry.index}: {' > '.join(entry.locations) or '-'}: {entry.outcome}"
                 f"{'; found ' + ', '.join(entry.found) if entry.found else ''}"
                 f"{'; not found ' + ', '.join(entry.not_found) if entry.not_found else ''}"
                 f" ({entry.ticks} ticks, {entry.distance_cm} cm, {entry.end_reason})")
        if result is not None:
            new = sorted({loc for _, loc in result.sightings})
            self.say(f"    saw {len(result.sightings)} (item, location) pair(s) at {', '.join(new) or 'no location'}")


def run(args: argparse.Namespace) -> int:
    from harness.agent.session import client_for
    from harness.commands.arguments import checked_task, configured, registered, writable
    from harness.experiment.trial import MapContext, TrialSpec, run_trial
    from harness.malmo.backends import services
    from clt_world import load_world

    cfg = configured(args)
    registered(CONSTRUAL_METHODS, args.construal, "--construal")
    registered(MAPS, args.map, "--map")
    for flag, path in (("--png", args.png), ("--record", args.record)):
        if path:
            writable(path, flag)        # before the trial, so that a typo costs no game time
    world = load_world(cfg.clt_dir, cfg.data.verify_checksums)
    task = checked_task(args.task, world)
    ctx = MapContext.build(cfg, world, args.map)
    spec = TrialSpec(task, args.construal, args.map, args.seed)
    narrator = Narrator() if args.verbose else None
    with services(cfg.backend, 1) as (address,):
        with client_for(address, cfg) as client:
            if args.record:
                outcome = _recorded(cfg, ctx, spec, client, narrator, args)
            else:
                outcome = run_trial(ctx, spec, client, observer=narrator, keep_paths=args.png is not None)
    row = dataclasses.replace(outcome.row, record=str(args.record)) if args.record else outcome.row
    json.dump(row.to_dict(), sys.stdout, indent=1)
    sys.stdout.write("\n")
    if args.png:
        from harness.report.trial_plot import plot_trial

        plot_trial(world, outcome, args.png)
        print(f"wrote {args.png}", file=sys.stderr)
    return 0


def _recorded(cfg, ctx, spec, client, narrator, args):
    """The trial with its game traffic written to ``--record`` (kept whatever the outcome)."""
    from harness.experiment.recording import RecordingObserver, header_meta
    from harness.experiment.trial import run_trial
    from harness.malmo.record import Recorder

    meta = header_meta(cfg, task=spec.task, construal=spec.construal, map=spec.map, seed=spec.seed)
    rec = Recorder(args.record, trial=f"{spec.task}/{spec.construal}/{spec.map}/{spec.seed}",
                   frames=cfg.experiment.record_frames, meta=meta)
    client.recorder = rec
    try:
        outcome = run_trial(ctx, spec, client, observer=RecordingObserver(rec, then=narrator),
                            keep_paths=args.png is not None)
    except BaseException as exc:
        rec.close(success=False, error=f"{type(exc).__name__}: {exc}")
        raise
    finally:
        client.recorder = None
    rec.close(success=outcome.row.result == "success")
    print(f"recorded {args.record}", file=sys.stderr)
    return outcome
