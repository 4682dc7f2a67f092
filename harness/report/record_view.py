"""A trial drawn from its record alone: a text timeline of plans and findings, and a picture of
each plan run's path over the town with the locations it planned to search, the items it saw,
the searches that failed and where it ended.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from clt_world import World
from clt_world.mission_terms import ITEM_OBS
from harness.malmo.record import Mission, Note, Record, Run
from harness.registry import MAPS

RUN_COLOURS = ("tab:red", "tab:purple", "tab:orange", "tab:cyan", "tab:brown", "tab:pink", "tab:olive",
               "tab:green", "tab:blue", "tab:gray")
_RUN_NOTES = {"plan_run_start", "plan_run_end"}


def _pt(p: Sequence[float] | None) -> str:
    return "?" if not p else f"({p[0]:.1f}, {p[1]:.1f})"


def _note_line(note: Note, width: int = 160) -> str:
    text = " ".join(f"{k}={json.dumps(v, separators=(',', ':'))}" for k, v in note.data.items())
    return f"[{note.kind}] {text if len(text) <= width else text[:width - 3] + '...'}"


def _visits(visits: Sequence[Sequence[Any]]) -> str:
    return "; ".join(f"{loc}: {', '.join(items)}" for loc, items in visits) or "(nothing to visit)"


def _planning_lines(data: dict[str, Any]) -> list[str]:
    """A ``planning`` note of the trial loop: the session's top plans and the ones run."""
    if data.get("no_plan"):
        return [f"planning session {data.get('session')}: no plan; a no-plan run searches "
                + _visits((data.get("chosen") or [{}])[0].get("visits") or [])]
    lines = [f"planning session {data.get('session')}: {data.get('plans')} plan(s); top:"]
    for p in data.get("top") or []:
        score = "-" if p.get("score") is None else f"{p['score']:.3f}"
        lines.append(f"  {score}  (level {p.get('level')}, depth {p.get('depth')})  {_visits(p.get('visits') or [])}")
    lines.append(f"  running {len(data.get('chosen') or [])}")
    return lines


def _trial_run_lines(data: dict[str, Any]) -> list[str]:
    score = "-" if data.get("score") is None else f"{data['score']:.3f}"
    return [f"  trial run {data.get('index')}: {data.get('outcome')}, score {score}, level {data.get('level')}, "
            f"depth {data.get('depth')}" + (" (no-plan run)" if data.get("no_plan") else "")]


_NOTE_LINES = {"planning": _planning_lines, "trial_run": _trial_run_lines}


def _plan(start: dict[str, Any]) -> str:
    return _visits([(v.get("location"), v.get("items") or []) for v in start.get("visits") or []])


def run_lines(run: Run) -> list[str]:
    """What one plan run planned, did and found."""
    s, e = run.start or {}, run.end or {}
    lines = [f"run {run.number}: plan {_plan(s)}" if run.start else f"run {run.number}: (no plan annotation)"]
    if run.start:
        lines.append(f"  start {_pt(s.get('start'))}, route {s.get('route_mode')}, motion {s.get('motion')}")
    for m in run.missions:
        end = m.end.get("reason") if m.end else "no end recorded"
        lines.append(f"  mission {m.number} (line {m.line}): {len(m.steps)} steps, ended: {end}")
    if not run.end:
        lines.append("  no plan_run_end note: the run did not finish in this record")
        return lines
    lines.append(f"  route {' > '.join(e.get('route') or []) or '(none)'}")
    for search in e.get("searches") or []:
        found, missing = search.get("found") or [], search.get("not_found") or []
        what = (f"found {', '.join(found)}" if found else "") + ("; " if found and missing else "") + \
               (f"NOT FOUND {', '.join(missing)}" if missing else "")
        lines.append(f"  {search.get('location')}: {what or 'nothing sought'} (points "
                     f"{', '.join(search.get('points_visited') or [])}; {search.get('reason')}, "
                     f"{search.get('ticks')} ticks)")
    seen = [tuple(p) for p in e.get("sightings") or []]
    sought = {i for v in s.get("visits") or [] for i in v.get("items") or []}
    per_loc = Counter(loc for _i, loc in seen)
    lines.append(f"  seen: {len(seen)} (item, location) sightings" +
                 (" (" + ", ".join(f"{loc} {n}" for loc, n in sorted(per_loc.items())) + ")" if seen else "") +
                 "; of the plan's items: " +
                 (", ".join(f"{i} @ {loc}" for i, loc in seen if i in sought) or "none"))
    failed = e.get("failed_searches") or []
    lines.append("  failed searches: " + (", ".join(f"{i} @ {loc}" for i, loc in failed) or "none"))
    lines.append(f"  end {_pt(e.get('end'))}: {e.get('end_reason')}, {'success' if e.get('success') else 'failed'}; "
                 f"{e.get('ticks')} ticks, {e.get('distance_cm')} cm, {e.get('steps')} steps")
    return lines


def timeline(record: Record, run: int | None = None) -> list[str]:
    """The record as text: header, then notes and plan runs in order (only run ``run`` if given)."""
    h = record.header
    missions = record.missions
    lines = [f"record {record.path}: trial {record.trial!r}, harness {h.get('harness')}, created {h.get('created')}, "
             f"{len(missions)} mission(s), {sum(len(m.steps) for m in missions)} steps"]
    if h.get("meta"):
        lines.append("meta: " + " ".join(f"{k}={json.dumps(v, separators=(',', ':'))}" for k, v in h["meta"].items()))
    if record.problem:
        lines.append(f"INCOMPLETE: {record.problem}")
    runs = [(r.line, run_lines(r)) for r in record.runs() if run is None or r.number == run]
    notes = [(n.line, _NOTE_LINES[n.kind](n.data) if n.kind in _NOTE_LINES else [_note_line(n)])
             for n in record.notes if n.kind not in _RUN_NOTES and run is None]
    for _line, text in sorted(runs + notes, key=lambda t: t[0]):
        lines.extend(text)
    if record.end is not None and run is None:
        extra = {k: v for k, v in record.end.items() if k not in ("event", "lines")}
        lines.append("end of record" + (": " + " ".join(f"{k}={json.dumps(v)}" for k, v in extra.items())
                                        if extra else ""))
    return lines


def _path(mission: Mission) -> list[tuple[float, float]]:
    out = []
    for obs in [mission.first, *(s.obs for s in mission.steps)]:
        if obs and isinstance(obs.get("XPos"), (int, float)) and isinstance(obs.get("ZPos"), (int, float)):
            out.append((float(obs["XPos"]), float(obs["ZPos"])))
    return out


def _items_seen(mission: Mission, range_name: str = ITEM_OBS) -> dict[str, tuple[float, float, str]]:
    """Dropped items the agent saw, by entity id: (x, z, name)."""
    seen: dict[str, tuple[float, float, str]] = {}
    for obs in [mission.first, *(s.obs for s in mission.steps)]:
        for e in (obs or {}).get(range_name, ()):
            if isinstance(e, dict) and e.get("name") != obs.get("Name") and "x" in e and "z" in e:
                seen.setdefault(str(e.get("id", (e["x"], e["z"]))), (float(e["x"]), float(e["z"]), str(e["name"])))
    return seen


def plot_record(world: World, record: Record, out: Path, run: int | None = None) -> None:
    """Each plan run's path in its own colour, its planned locations outlined, the sought items
    found (stars) and not found (crosses) at their location, every dropped item seen (dots), and
    where each run ended (squares)."""
    from harness.report.path_plot import save, town_axes

    runs = [r for r in record.runs() if run is None or r.number == run]
    map_name = next((r.start.get("map") for r in runs if r.start and r.start.get("map")),
                    (record.header.get("meta") or {}).get("map", MAPS.builtins()[-1]))
    highlight = {}
    for r in runs:
        for v in (r.start or {}).get("visits") or []:
            highlight.setdefault(v.get("location"), RUN_COLOURS[(r.number - 1) % len(RUN_COLOURS)])
    title = f"{record.trial}" + (f", run {run}" if run is not None else f", {len(runs)} run(s)")
    fig, ax = town_axes(world, map_name, title, highlight)
    dots: dict[str, tuple[float, float, str]] = {}
    for r in runs:
        colour = RUN_COLOURS[(r.number - 1) % len(RUN_COLOURS)]
        ok = (r.end or {}).get("success")
        label = f"run {r.number}" + ("" if r.end is None else (": success" if ok else ": failed"))
        for k, m in enumerate(r.missions):
            path = _path(m)
            dots.update(_items_seen(m))
            if path:
                px, pz = zip(*path)
                ax.plot(px, pz, "-", color=colour, lw=1.1, label=label if k == 0 else None)
                ax.plot(px[0], pz[0], "^", color=colour, ms=7)
        end = (r.end or {}).get("end")
        if end:
            ax.plot(end[0], end[1], "s", color=colour, ms=7, mec="black")
            ax.annotate(str(r.number), end, fontsize=8, color=colour, xytext=(4, 4), textcoords="offset points")
        for search in (r.end or {}).get("searches") or []:
            try:
                mx, mz = world.town.location(search["location"]).middle
            except KeyError:
                continue
            for k, item in enumerate(search.get("found") or []):
                ax.plot(mx, mz, "*", color="tab:green", ms=11, mec="black")
                ax.annotate(item, (mx, mz), fontsize=7, color="darkgreen", xytext=(6, -9 * k), textcoords="offset points")
            for k, item in enumerate(search.get("not_found") or []):
                ax.plot(mx, mz, "X", color="tab:red", ms=9, mec="black")
                ax.annotate(f"{item}?", (mx, mz), fontsize=7, color="darkred", xytext=(6, 9 * (k + 1)),
                            textcoords="offset points")
    if dots:
        dx, dz, _ = zip(*dots.values())
        ax.plot(dx, dz, ".", color="black", ms=3, label=f"items seen ({len(dots)})")
    ax.plot([], [], "*", color="tab:green", mec="black", label="sought, found")
    ax.plot([], [], "X", color="tab:red", mec="black", label="sought, not found")
    ax.plot([], [], "^", color="black", label="run start")
    ax.plot([], [], "s", color="white", mec="black", label="run end")
    save(fig, ax, out)
