"""One trial: construe, plan, act in the game, learn, re-plan (the paper's Figure 1).

Each planning session construes every level of the trial's method from the initial beliefs and
the facts learned so far, plans and ranks (:mod:`harness.planning`), and runs the best
``plans_per_replan`` plans, each as one mission (:func:`harness.agent.plan_run.run_plan`). What a
run saw becomes facts (:mod:`.learning`) before the next session. The trial stops when a run
finds every item of its plan (or nothing is left to visit), or after ``trial.max_plans`` runs.
With no plan at all, one location drawn with the trial's seeded generator is searched for the
task item (a no-plan run). The first mission starts at the seed's start; each next one where the
last search ended.

The loop talks to the game only through the MalmoEnv client it is given, so one worker keeps
one connection across its trials.
"""

from __future__ import annotations

import datetime as _dt
import logging
import random
import subprocess
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType
from typing import Protocol

import mission_xml
from clt_world.paths import source_checkout
from harness import __version__
from harness.agent.navigation import Navigator, Point
from harness.agent.plan_run import PlanRunResult, PlanVisit, run_plan
from harness.agent.session import mission_factory, navigator, search_ticks
from harness.config import Config, config_hash
from harness.construal import CONSTRUAL_METHODS, ConstrualParams, Knowledge, construe, initial_beliefs
from harness.experiment.learning import TrialMemory
from harness.experiment.row import RunEntry, TrialRow
from harness.malmo.client import MalmoEnvClient
from harness.planning import Level, Plan, PlannerSettings, PlanningSession, Recipes, ScoreRule, plan_session
from clt_world import World
from harness.registry import load_plugins

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class TrialSpec:
    task: str
    construal: str
    map: str
    seed: int


class TrialObserver(Protocol):
    """Who follows a trial as it goes (``clt trial -v`` narrates; a recorder annotates)."""

    def planned(self, number: int, session: PlanningSession | None, chosen: Sequence[Plan]) -> None: ...

    def ran(self, entry: RunEntry, result: PlanRunResult | None) -> None: ...


@dataclass(frozen=True)
class MapContext:
    """What every trial on one map under one config shares (built once per worker and map)."""
    cfg: Config
    world: World
    map_name: str
    knowledge: Knowledge
    recipes: Recipes
    nav: Navigator
    params: ConstrualParams
    config_hash: str
    tie_order: tuple[str, ...] | None = None   # authors expansion: conceptnet.xlsx's location order

    @classmethod
    def build(cls, cfg: Config, world: World, map_name: str, knowledge: Knowledge | None = None) -> MapContext:
        load_plugins(cfg.plugins)     # in every process that runs trials: a sweep's workers and Ray actors
        if knowledge is None:
            from harness.knowledge.build import build_knowledge

            knowledge = build_knowledge(world, map_name, cfg)
        tie_order = None
        if cfg.trial.expansion == "authors":
            from harness.knowledge import authors

            table = authors.load_table(cfg.clt_dir, cfg.data.verify_checksums)
            tie_order = authors.location_order(table, map_name, knowledge.locations)
        return cls(cfg, world, map_name, knowledge, Recipes.from_items(world.items), navigator(world, cfg),
                   ConstrualParams.from_config(cfg.construal), config_hash(cfg), tie_order)


@dataclass(frozen=True)
class TrialOutcome:
    row: TrialRow
    results: tuple[PlanRunResult, ...]     # the plan runs as run_plan returned them (paths when kept)


def level_values(method: str, params: ConstrualParams) -> tuple[float, ...]:
    """Each level's hop count or threshold, as the authors' score reads it (the method's entry
    in the construal registry says which)."""
    return CONSTRUAL_METHODS.get(method).level_values(params)


def planner_settings(cfg: Config, method: str, n_locations: int, params: ConstrualParams,
                     tie_order: tuple[str, ...] | None = None) -> PlannerSettings:
    t = cfg.trial
    rule = ScoreRule(t.scoring, n_locations, params.levels(method), t.location_weight, t.abstraction_weight,
                     t.make_penalty)
    return PlannerSettings(t.expansion, t.max_expansions, t.plan_cap, rule, keep_top=t.plans_per_replan,
                           tie_order=tie_order)


def run_trial(ctx: MapContext, spec: TrialSpec, client: MalmoEnvClient, *,
              observer: TrialObserver | None = None, keep_paths: bool = False) -> TrialOutcome:
    cfg, world = ctx.cfg, ctx.world
    if spec.map != ctx.map_name:
        raise ValueError(f"trial on map {spec.map!r} given the context of map {ctx.map_name!r}")
    started = _now()
    t_start = time.perf_counter()
    method = spec.construal
    knowledge, params = ctx.knowledge, ctx.params
    settings = planner_settings(cfg, method, len(knowledge.locations), params, ctx.tie_order)
    values = level_values(method, params)
    beliefs = initial_beliefs(knowledge)
    memory = TrialMemory(cfg.agent.negative_facts, same_kind(world, cfg.agent.identification),
                         keeps_possession=cfg.trial.expansion == "paper")
    no_plan_draws = random.Random(spec.seed)
    position: Point = mission_xml.agent_start(world, spec.seed)
    entries: list[RunEntry] = []
    results: list[PlanRunResult] = []
    plan_time = run_time = 0.0
    sessions = no_plan_runs = capped = 0
    success = False
    while not success and len(entries) < cfg.trial.max_plans:
        t0 = time.perf_counter()
        sessions += 1
        facts = memory.facts
        levels = [Level(k, values[k], construe(method, beliefs, facts, k, knowledge, params))
                  for k in range(params.levels(method))]
        session = plan_session(levels, spec.task, ctx.recipes, frozenset(memory.possession), settings, spec.seed)
        capped += session.capped_depths
        chosen = list(session.ranked[:cfg.trial.plans_per_replan])
        no_plan = not chosen
        if no_plan:
            no_plan_runs += 1
            location = no_plan_draws.choice(knowledge.locations)
            chosen = [Plan.of(((location, (spec.task,)),), knowledge.locations, score=float("nan"))]
        plan_time += time.perf_counter() - t0
        if observer is not None:
            observer.planned(sessions, None if no_plan else session, chosen)
        for plan in chosen:
            if not plan.visits:          # everything needed is in possession
                success = True
                break
            t0 = time.perf_counter()
            result = _run(ctx, spec, client, plan, position, len(entries) + 1, keep_paths)
            run_time += time.perf_counter() - t0
            memory.learn(result)
            position = result.end
            entry = _entry(len(entries) + 1, plan, no_plan, result)
            entries.append(entry)
            results.append(result)
            if observer is not None:
                observer.ran(entry, result)
            if result.success:
                success = True
                break
            if len(entries) >= cfg.trial.max_plans:
                break
    row = TrialRow(
        trial_id=f"{ctx.config_hash[:12]}/{spec.task}/{method}/{spec.map}/{spec.seed}",
        task=spec.task, construal=method, map=spec.map, seed=spec.seed,
        plans_per_replan=cfg.trial.plans_per_replan, condition=cfg.name, config_hash=ctx.config_hash,
        vector_source=knowledge.vector_source, motion=cfg.agent.motion, route=cfg.agent.route,
        expansion=cfg.trial.expansion, scoring=cfg.trial.scoring, identification=cfg.agent.identification,
        negative_facts=cfg.agent.negative_facts, backend=cfg.backend.kind, code_version=code_version(),
        start_time=started, end_time=_now(), plan_time_s=round(plan_time, 4), run_time_s=round(run_time, 4),
        total_time_s=round(time.perf_counter() - t_start, 4),
        ticks=sum(e.ticks for e in entries), distance_cm=sum(e.distance_cm for e in entries),
        observations=len(memory.sightings), planning_sessions=sessions, no_plan_runs=no_plan_runs,
        plan_runs=len(entries), result="success" if success else "failure",
        last_plan=entries[-1].sought if entries else (), capped_depths=capped, runs=tuple(entries))
    return TrialOutcome(row, tuple(results))


def _run(ctx: MapContext, spec: TrialSpec, client: MalmoEnvClient, plan: Plan, position: Point, number: int,
         keep_path: bool) -> PlanRunResult:
    cfg = ctx.cfg
    summary = mission_xml.mission_summary(spec.task, spec.map, spec.seed, number)
    build = mission_factory(ctx.world, cfg, map_name=spec.map, seed=spec.seed, summary=summary)
    visits = [PlanVisit(loc, items) for loc, items in plan.visits]
    return run_plan(client, ctx.world, ctx.nav, map_name=spec.map, plan=visits, start=position, mission_for=build,
                    route_mode=cfg.agent.route, search_ticks=search_ticks(cfg),
                    identification=cfg.agent.identification, location_lookup=cfg.agent.location_lookup,
                    keep_path=keep_path)


def _entry(index: int, plan: Plan, no_plan: bool, r: PlanRunResult) -> RunEntry:
    found = tuple(i for s in r.searches for i in s.found)
    sought = {i for _, items in plan.visits for i in items}
    return RunEntry(
        index=index, no_plan=no_plan, score=None if no_plan else plan.score,
        level=None if no_plan else plan.level, depth=None if no_plan else plan.depth,
        sought=plan.visits, locations=r.route, found=found,
        not_found=tuple(sorted(sought - set(found))), outcome="success" if r.success else "failure",
        end_reason=r.end_reason, ticks=r.ticks, distance_cm=r.distance_cm, path_blocks=r.path_blocks,
        start=_rounded(r.start), end=_rounded(r.end))


def _itself(world: World) -> Callable[[str], Sequence[str]]:
    return lambda item: (item,)


def _every_row_of_its_type(world: World) -> Callable[[str], Sequence[str]]:
    return lambda item: world.items.names_of_type(world.items[item].malmo_type)


#: ``agent.identification`` -> what a failed search strikes off: the item itself (narrowed), or every
#: row of its Malmo type (type). A mode missing here is an error, never a quiet fall-back to another.
KINDS_BY_IDENTIFICATION: Mapping[str, Callable[[World], Callable[[str], Sequence[str]]]] = MappingProxyType({
    "narrowed": _itself,
    "type": _every_row_of_its_type,
})


def same_kind(world: World, identification: str) -> Callable[[str], Sequence[str]]:
    """item -> the names a search for it cannot tell apart under ``identification``."""
    try:
        kinds = KINDS_BY_IDENTIFICATION[identification]
    except KeyError:
        raise ValueError(f"identification {identification!r} is not one of "
                         f"{', '.join(KINDS_BY_IDENTIFICATION)}") from None
    return kinds(world)


def _rounded(p: Point) -> tuple[float, float]:
    return (round(float(p[0]), 3), round(float(p[1]), 3))


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


@lru_cache(maxsize=1)
def code_version() -> str:
    """The package version and, in a git checkout, ``git describe`` of the code that ran."""
    checkout = source_checkout()
    if checkout is None:        # installed: no repository of ours to describe
        return __version__
    try:
        described = subprocess.run(["git", "describe", "--always", "--dirty", "--tags"], cwd=checkout,
                                   capture_output=True, text=True, timeout=5, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return __version__
    return f"{__version__}+{described}" if described else __version__
