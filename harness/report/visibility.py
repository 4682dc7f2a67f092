"""Can the task be seen at all? The world census of every (map, seed) a condition ran, per task.

For each trial world the report rebuilds the condition's mission from the config its store
recorded, takes its census on a mock server (:mod:`harness.experiment.census`: the world run for
its first ticks, as Malmo would draw it and vanilla would settle it) and counts, per task and map,
the share of seeds in which

- the task item can be seen: an item or block of its Malmo type is seen from the ground in some
  location of the map (by type, as the authors' identification sees it);
- it can be made from what is seen: the task item, or every item of one of its recipe expansion
  depths (``harness.planning.recipes``), can be seen that way.

A task that cannot be seen in a seed's world fails in that world whatever the construal, so these
shares bound its success rate; next to it, the success rate of the same trials.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping

import pandas as pd

from clt_world import World
from harness.experiment.census import Census, take_census
from harness.planning.recipes import Recipes
from harness.report.axes import maps
from harness.report.results import Source

log = logging.getLogger(__name__)


def condition_censuses(rows: pd.DataFrame, sources: Iterable[Source], world: World) -> dict[str, dict[tuple[str, int], Census]]:
    """Per condition label, the census of each (map, seed) its trials ran in; a condition whose
    store did not record its config is left out, with a WARNING."""
    from harness.config import config_from_mapping
    from harness.experiment.census import census_service
    from mission_xml import build_mission

    settings = {(str(s.directory), h): v for s in sources for h, v in s.settings.items()}
    worlds = rows[["label", "source", "config_hash", "map", "seed"]].drop_duplicates()
    out: dict[str, dict[tuple[str, int], Census]] = {}
    with census_service() as (host, port):
        for (label, source, config_hash), part in worlds.groupby(["label", "source", "config_hash"], sort=False):
            stored = settings.get((source, config_hash))
            if stored is None:
                log.warning("%s: the store has no config for condition %s: no census (run its sweep again to "
                            "record it)", source, label)
                continue
            cfg = config_from_mapping(stored, f"{source} (condition {label})")
            out[label] = {(m, int(s)): take_census(build_mission(world, cfg.mission, map_name=m, seed=int(s)),
                                                   world.town, m, host, port)
                          for m, s in part[["map", "seed"]].itertuples(index=False)}
    return out


def makeable(task: str, seen: frozenset[str], world: World, recipes: Recipes, max_depth: int) -> tuple[bool, bool]:
    """(the task item is seen, it or a whole expansion depth is seen), by Malmo type."""
    def is_seen(name: str) -> bool:
        return world.items[name].malmo_type in seen

    depth: tuple[str, ...] | None = (task,)
    item_seen = is_seen(task)
    any_depth = False
    for _ in range(max_depth + 1):
        if depth is None:
            break
        if all(is_seen(n) for n in depth):
            any_depth = True
            break
        depth = recipes.expand(depth)
    return item_seen, any_depth


def task_visibility(rows: pd.DataFrame, censuses: Mapping[tuple[str, int], Census], world: World,
                    order: Iterable[str], max_depth: int = 4) -> pd.DataFrame:
    """Per task: the share of seeds (%) in which it is seen and in which it can be made from what
    is seen, and the success rate (%), per map."""
    recipes = Recipes.from_items(world.items)
    table: dict[str, dict[str, float]] = {}
    tasks = [t for t in order if t in set(rows["task"])] + sorted(set(rows["task"]) - set(order))
    for task in tasks:
        line: dict[str, float] = {}
        for m in maps(rows["map"]):
            trials = rows[(rows["task"] == task) & (rows["map"] == m)]
            seeds = sorted({int(s) for s in trials["seed"]} & {s for (cm, s) in censuses if cm == m})
            if not seeds:
                continue
            found = [makeable(task, censuses[(m, s)].types_seen(), world, recipes, max_depth) for s in seeds]
            line[f"seen {m}"] = 100.0 * sum(f[0] for f in found) / len(found)
            line[f"makeable {m}"] = 100.0 * sum(f[1] for f in found) / len(found)
            line[f"success {m}"] = 100.0 * float((trials["result"] == "success").mean())
        table[task] = line
    columns = [f"{kind} {m}" for kind in ("seen", "makeable", "success") for m in maps(rows["map"])]
    return pd.DataFrame.from_dict(table, orient="index").reindex(columns=columns).dropna(axis=1, how="all")


def census_totals(censuses: Mapping[tuple[str, int], Census]) -> pd.DataFrame:
    """Per map, the items drawn, seen, moved, hidden and removed, and the blocks and floating
    blocks, summed over the seeds."""
    totals: dict[str, dict[str, int]] = {}
    for (m, _), census in censuses.items():
        t = totals.setdefault(m, {})
        for k, v in census.totals().items():
            t[k] = t.get(k, 0) + v
    return pd.DataFrame.from_dict(totals, orient="index").reindex([m for m in maps(m for m, _ in censuses) if m in totals])
