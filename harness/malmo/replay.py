"""Replaying a record: each recorded mission started afresh, its commands re-sent step by step,
and what comes back compared with what was recorded.

Compared at every step where an observation arrived (the newest on each side): the position
(``XPos``/``YPos``/``ZPos``, apart by more than a tolerance in blocks), the sightings (the names in
every NearbyEntities range other than the agent, the block names of every Grid), the inventory
(non-empty slots) and whether the mission has ended. Entity ids and yaws are drawn at random by
the game and are not compared. A mission's replay stops at its first divergence (what follows
depends on it); the next mission starts afresh from its own recorded XML.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

from harness.malmo.client import MalmoEnvClient, MissionError, mission_element, producer_names
from harness.malmo.observation import Observation
from harness.malmo.record import Mission, Record

log = logging.getLogger(__name__)
Names = tuple[tuple[str, ...], tuple[str, ...]]


@dataclass(frozen=True)
class Divergence:
    step: int          # 0: the mission's first observation; k: the k-th recorded step
    line: int          # the record line of that step
    what: str          # position | sightings | inventory | mission end | start
    recorded: str
    replayed: str


@dataclass(frozen=True)
class MissionReplay:
    mission: int
    run: int | None
    steps_recorded: int
    steps_replayed: int
    max_position_error: float          # blocks, over the steps compared
    divergence: Divergence | None


def position(obs: dict[str, Any]) -> tuple[float, float, float] | None:
    try:
        return (float(obs["XPos"]), float(obs["YPos"]), float(obs["ZPos"]))
    except (KeyError, TypeError, ValueError):
        return None


def sightings(obs: dict[str, Any], names: Names) -> dict[str, tuple[str, ...]]:
    """Per NearbyEntities range and per Grid, the sorted names it shows (the agent left out)."""
    grids, ranges = names
    agent = obs.get("Name")
    out: dict[str, tuple[str, ...]] = {}
    for key in ranges:
        out[key] = tuple(sorted({str(e.get("name")) for e in obs.get(key, ()) if isinstance(e, dict)
                                 and e.get("name") != agent}))
    for key in grids:
        out[key] = tuple(sorted(set(map(str, obs.get(key, ())))))
    return out


def inventory(obs: dict[str, Any]) -> tuple[tuple[str, int], ...]:
    return tuple((s.item, s.size) for s in Observation(raw=obs).held())


def _fmt_pos(p: tuple[float, float, float] | None) -> str:
    return "none" if p is None else "(" + ", ".join(f"{v:.3f}" for v in p) + ")"


def _difference(what: str, a: set[str], b: set[str]) -> tuple[str, str]:
    return (f"{what} has {', '.join(sorted(a - b)) or 'nothing more'}",
            f"{what} has {', '.join(sorted(b - a)) or 'nothing more'}")


def position_error(a: dict[str, Any], b: dict[str, Any]) -> float:
    """Blocks between two observed positions (0 when either has none)."""
    pa, pb = position(a), position(b)
    return math.dist(pa, pb) if pa and pb else 0.0


def compare(recorded: dict[str, Any], replayed: dict[str, Any], names: Names,
            tolerance: float) -> tuple[str, str, str] | None:
    """The first difference between two observations as (what, recorded, replayed), or None."""
    pa, pb = position(recorded), position(replayed)
    error = position_error(recorded, replayed)
    if (pa is None) != (pb is None) or error > tolerance:
        return ("position", _fmt_pos(pa), f"{_fmt_pos(pb)}, {error:.3f} blocks apart" if pa and pb
                else _fmt_pos(pb))
    sa, sb = sightings(recorded, names), sightings(replayed, names)
    for key in sa:
        if sa[key] != sb[key]:
            return ("sightings", *_difference(key, set(sa[key]), set(sb[key])))
    ia, ib = inventory(recorded), inventory(replayed)
    if ia != ib:
        return ("inventory", repr(list(ia)), repr(list(ib)))
    return None


def replay_mission(client: MalmoEnvClient, mission: Mission, tolerance: float) -> MissionReplay:
    """Start ``mission`` afresh on ``client``, re-send its steps and compare."""
    names = producer_names(mission_element(mission.xml))
    worst = 0.0

    def result(steps: int, divergence: Divergence | None) -> MissionReplay:
        if not client.done:
            client.quit_mission()
        return MissionReplay(mission.number, mission.run, len(mission.steps), steps, worst, divergence)

    try:
        first = client.start_mission(mission.xml)
    except MissionError as exc:
        return result(0, Divergence(0, mission.line, "start", "the mission started", f"it did not: {exc}"))
    recorded, replayed = mission.first, first.raw
    diff = compare(recorded, replayed, names, tolerance)
    if diff:
        return result(0, Divergence(0, mission.line, *diff))
    worst = position_error(recorded, replayed)
    for step in mission.steps:
        if client.done:
            return result(step.index - 1, Divergence(step.index, step.line, "mission end", "the mission ran on",
                                                     "the mission had ended"))
        reply = client.step(step.commands)
        if step.obs is not None:
            recorded = step.obs
        if reply.fresh:
            replayed = reply.observation.raw
        if step.obs is not None or reply.fresh:
            diff = compare(recorded, replayed, names, tolerance)
            if diff:
                return result(step.index, Divergence(step.index, step.line, *diff))
            worst = max(worst, position_error(recorded, replayed))
        if step.done != reply.done:
            state = {True: "the mission ended", False: "the mission ran on"}
            return result(step.index, Divergence(step.index, step.line, "mission end", state[step.done],
                                                 state[reply.done]))
    return result(len(mission.steps), None)


def replay_record(record: Record, client: MalmoEnvClient, tolerance: float = 0.01) -> list[MissionReplay]:
    record.runs()   # numbers each mission's plan run
    out = []
    for mission in record.missions:
        r = replay_mission(client, mission, tolerance)
        log.info("mission %d: %s", mission.number, "identical" if r.divergence is None else r.divergence.what)
        out.append(r)
    return out
