"""Walking through the blocks a mission draws, and teleporting as walking would (real mock servers).

The crowded location is chosen from the data (the most standing blocks per interior column under
the paper's placement), not by trying seeds; walls and fences are drawn into real missions.
"""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

import mission_xml
from clt_world.mission_terms import GROUND_Y
from harness import PROJECT_ROOT
from harness.agent.body import Body
from harness.agent.plan_run import PlanVisit, run_plan
from harness.agent.search import search_location
from harness.agent.session import client_for, mission_factory, navigator, search_ticks
from harness.agent.sightings import SightingLog
from harness.config import config_from_mapping, load_config
from harness.malmo.backends import MockServer
from mission_xml.placement import interior_columns

MOTIONS = ("continuous", "teleport")
PAPER_MISSION = load_config(PROJECT_ROOT / "configs" / "paper.yaml").mission
PAPER_PLACEMENT = PAPER_MISSION.placement
SEED = 0


@pytest.fixture(scope="module")
def mock():
    server = MockServer()
    yield server.address
    server.stop()


def config(motion: str, **agent):
    return config_from_mapping({"agent": {"motion": motion, **agent}, "backend": {"kind": "mock"},
                                "mission": {"placement": PAPER_PLACEMENT, "terrain": PAPER_MISSION.terrain}})


def most_crowded(world, map_name: str):
    placed = mission_xml.item_placements(world, map_name, SEED, PAPER_PLACEMENT)
    standing = Counter(p.location for p in placed if p.draw == "block" and p.y >= GROUND_Y)
    return max(world.town.locations(map_name), key=lambda loc: standing[loc.name] / len(interior_columns(loc)))


def search(world, address, motion, location, map_name="low", extra=(), **agent):
    """The search pattern at ``location`` for an item that is not there, from its entrance."""
    cfg = config(motion, **agent)
    nav = navigator(world, cfg)
    xml = mission_factory(world, cfg, map_name=map_name, seed=SEED)(location.entrance)
    if extra:
        xml = with_blocks(xml, extra)
    trace = []
    with client_for(address, cfg) as client:
        log = SightingLog(world.items, world.town, map_name)
        body = Body(client, client.start_mission(xml), lambda o: (log(o), trace.append(o)))
        body.wait_for_position()
        result = search_location(nav, body, log, location, ("no such item",), search_ticks(cfg))
    return result, body, [(o.x, o.z) for o in trace if o.has_position]


def with_blocks(xml: str, cuboids) -> str:
    extra = "".join(f'<DrawCuboid type="{t}" x1="{x1}" y1="{y1}" z1="{z1}" x2="{x2}" y2="{y2}" z2="{z2}"/>'
                    for t, x1, y1, z1, x2, y2, z2 in cuboids)
    out = xml.replace("</DrawingDecorator>", extra + "</DrawingDecorator>", 1)
    mission_xml.validate_mission(out)
    return out


def test_the_most_crowded_location_is_searched_to_the_end_in_both_motions(world, mock):
    location = most_crowded(world, "low")
    placed = [p for p in mission_xml.item_placements(world, "low", SEED, PAPER_PLACEMENT)
              if p.location == location.name]
    standing = {(p.x, p.z) for p in placed if p.draw == "block" and p.y >= GROUND_Y}
    assert len(standing) > len(interior_columns(location)) / 3      # crowded indeed
    runs, reached = {}, {}
    for motion in MOTIONS:
        result, body, points = search(world, mock, motion, location)
        assert result.reason == "pattern_done", (motion, result)
        # the authors' draws wall some points in (blocks at head height): skipped, the rest visited
        assert sorted(result.points_visited + result.unreachable) == sorted(
            ("entrance", "middle", "north", "east", "south", "west")), motion
        assert len(result.points_visited) >= 4
        assert result.ticks < search_ticks(config(motion))           # well within the budget
        runs[motion] = (result.ticks, body.stats.distance_cm)
        reached[motion] = (result.points_visited, result.unreachable)
    assert reached["continuous"] == reached["teleport"]
    (walk_ticks, walk_cm), (hop_ticks, hop_cm) = runs["continuous"], runs["teleport"]
    assert hop_ticks == pytest.approx(walk_ticks, rel=0.2) and hop_cm == pytest.approx(walk_cm, rel=0.2)


def test_a_walled_in_search_point_is_reported_and_skipped(world, mock):
    location = world.town.location("church")
    nx, nz = (int(np.floor(c)) for c in location.search_points()[2][1])     # the north point
    ring = [("fence", nx - 2, 4, nz - 2, nx + 2, 4, nz - 2), ("fence", nx - 2, 4, nz + 2, nx + 2, 4, nz + 2),
            ("fence", nx - 2, 4, nz - 1, nx - 2, 4, nz + 1), ("fence", nx + 2, 4, nz - 1, nx + 2, 4, nz + 1)]
    for motion in MOTIONS:
        result, _body, _points = search(world, mock, motion, location, extra=ring)
        assert result.unreachable == ("north",), motion
        assert result.points_visited == ("entrance", "middle", "east", "south", "west"), motion
        assert result.reason == "pattern_done" and result.ticks < search_ticks(config(motion)) / 2


def test_a_teleport_search_runs_out_of_its_budget_where_walking_does(world, mock):
    location = world.town.location("landfill")
    runs = {}
    for motion in MOTIONS:
        result, body, _points = search(world, mock, motion, location, search_seconds=12.0)   # 240 ticks
        assert result.reason == "time_up", (motion, result)
        runs[motion] = result
    walked, hopped = runs["continuous"], runs["teleport"]
    assert hopped.points_visited == walked.points_visited
    budget = search_ticks(config("teleport", search_seconds=12.0))
    assert hopped.ticks >= budget and walked.ticks >= budget
    assert hopped.ticks == pytest.approx(walked.ticks, rel=0.1)
    # with the whole minute, the pattern is done, and teleporting it charges what walking it takes
    whole = {m: search(world, mock, m, location)[0] for m in MOTIONS}
    assert whole["continuous"].reason == whole["teleport"].reason == "pattern_done"
    assert whole["teleport"].ticks == pytest.approx(whole["continuous"].ticks, rel=0.1)


def test_teleport_plan_runs_read_as_walking_in_ticks_and_distance(world, mock):
    location = most_crowded(world, "low")
    item = next(p for p in mission_xml.item_placements(world, "low", SEED, PAPER_PLACEMENT)
                if p.location == location.name and p.malmo_type != "air")
    start = (111.0, 713.0)
    runs = {}
    for motion in MOTIONS:
        cfg = config(motion)
        with client_for(mock, cfg) as client:
            runs[motion] = run_plan(client, world, navigator(world, cfg), map_name="low",
                                    plan=[PlanVisit(location.name, (item.name,))], start=start,
                                    mission_for=mission_factory(world, cfg, map_name="low", seed=SEED),
                                    search_ticks=search_ticks(cfg))
    walked, hopped = runs["continuous"], runs["teleport"]
    assert walked.found() == hopped.found() == {item.name: True}
    assert hopped.distance_cm > 0 and hopped.distance_cm == pytest.approx(walked.distance_cm, rel=0.15)
    assert hopped.ticks == pytest.approx(walked.ticks, rel=0.15)
    assert hopped.steps * 3 < walked.steps                          # and it is still a fast-forward


def test_the_missions_time_limit_ends_a_teleport_run_where_it_ends_a_walk(world, mock):
    # 100 ticks (5 s of game time) do not take the agent from the crossroads to the farm
    runs = {}
    for motion in MOTIONS:
        cfg = config_from_mapping({"agent": {"motion": motion}, "backend": {"kind": "mock"},
                                   "mission": {"placement": PAPER_PLACEMENT, "terrain": PAPER_MISSION.terrain,
                                               "time_limit_ms": 5000}})
        with client_for(mock, cfg) as client:
            runs[motion] = run_plan(client, world, navigator(world, cfg), map_name="high",
                                    plan=[PlanVisit("farm", ("no such item",))], start=(111.0, 713.0),
                                    mission_for=mission_factory(world, cfg, map_name="high", seed=SEED),
                                    search_ticks=search_ticks(cfg))
    walked, hopped = runs["continuous"], runs["teleport"]
    assert walked.end_reason == hopped.end_reason == "time_up"
    assert 95 <= walked.ticks <= 100 and walked.ticks <= hopped.ticks < walked.ticks + 15  # a hop may overrun
    assert hopped.end == pytest.approx(walked.end, abs=4.0)          # about as far along the way


def test_a_teleport_search_is_the_walk_fast_forwarded(world, mock):
    """In the most crowded location, the teleporting agent's walker takes the walker's path to the
    last bit wherever it is shown a view (a view at every tick it sees anything new), sees the
    same things, and ends where, when and how far the walker does."""
    location = most_crowded(world, "low")
    runs = {}
    for motion in MOTIONS:
        cfg = config(motion)
        shown: dict[int, tuple[float, float]] = {}
        with client_for(mock, cfg) as client:
            log = SightingLog(world.items, world.town, "low", identification="type")
            xml = mission_factory(world, cfg, map_name="low", seed=SEED)(location.entrance)
            body = Body(client, client.start_mission(xml),
                        lambda o: (log(o), shown.__setitem__(o.total_time, (o.x, o.z))))
            body.wait_for_position()
            result = search_location(navigator(world, cfg), body, log, location, ("no such item",),
                                     search_ticks(cfg))
        runs[motion] = (result, body, shown, {k: set(v) for k, v in log.seen.items()})
    (walked, walker, steps, seen), (hopped, hopper, views, hop_seen) = runs["continuous"], runs["teleport"]
    assert hop_seen == seen and len(seen) > 20
    assert (hopped.points_visited, hopped.unreachable, hopped.reason) == \
        (walked.points_visited, walked.unreachable, walked.reason)
    assert (hopper.ticks, hopper.stats.distance_cm) == (walker.ticks, walker.stats.distance_cm)
    assert hopper.stats.path_blocks == walker.stats.path_blocks > 10          # the walker's path, summed alike
    assert hopper.position == pytest.approx(walker.position, abs=1e-3)      # tp writes 3 decimals
    moved = [t for t in views if t > 0]
    assert len(moved) > 100 and all(views[t] == steps[t] for t in moved)     # to the last bit
    # and it takes far fewer Steps, even here, where it jumps wherever the walker picks an item up
    assert hopper.stats.steps * 4 < walker.stats.steps


def test_items_at_the_edge_of_item_obs_are_seen_in_both_motions_or_in_neither(world, mock):
    """A straight diagonal walk across the (emptied) landfill past items whose nearest approach
    is 2.7 or 2.8 blocks, and 3.2 or 3.3 (item_obs: |dx| < 3 and |dz| < 3: on a diagonal an item
    2.8 blocks off is in range for half a block of the way): what each motion's agent is shown of
    them is the same, the near ones and not the far ones."""
    import re

    kinds = ("apple", "bone", "book", "coal", "egg", "flint", "paper", "stick")
    start, end = (70.9, 597.5), (88.9, 615.5)            # z - x = 526.6 along the way
    # an item at (x + 0.5, z + 0.5) comes within |z - x - 526.6| / 2 of the walker, which it is
    # when the walker is near x + 0.5 + (z - x - 526.6) / 2, on its way here
    offsets = (532, 533, 521, 520)                        # 2.7 and 3.2 to one side, 2.8 and 3.3 to the other
    items = [(kinds[k], 75 + k, 75 + k + offsets[k % 4]) for k in range(len(kinds))]
    near = {kind for k, (kind, _, _) in enumerate(items) if offsets[k % 4] in (532, 521)}
    drawing = "".join(f'<DrawItem x="{x}" y="{GROUND_Y}" z="{z}" type="{kind}"/>' for kind, x, z in items)
    seen = {}
    for motion in MOTIONS:
        cfg = config(motion, astar="ours")                 # straight across, not cell by cell
        xml = mission_factory(world, cfg, map_name="low", seed=SEED)(start)
        xml = re.sub(r"<Draw(Item|Block) [^>]*/>", "", xml)     # the landfill emptied
        xml = xml.replace("</DrawingDecorator>", drawing + "</DrawingDecorator>", 1)
        shown: set[str] = set()
        with client_for(mock, cfg) as client:
            body = Body(client, client.start_mission(xml),
                        lambda o: shown.update(e.name for e in o.items_in("item_obs")))
            leg = navigator(world, cfg).walk_to(body, end)
        assert leg.outcome == "reached", (motion, leg)
        seen[motion] = shown & set(kinds)
    assert seen["continuous"] == seen["teleport"] == near


def test_an_item_the_walker_picks_up_vanishes_from_both_motions_views_at_the_same_tick(world, mock):
    """A straight diagonal walk across the (emptied) landfill over an apple (0.42 blocks from the
    way: the walker picks it up) and past a bone 2.8 blocks off (seen, out of pickup reach): each
    item is first and last shown at the same tick in both motions, the apple only until the tick
    the walker reaches it, and both bodies end up holding it. (Teleporting, the look-around taken
    before the walker got there still holds the apple: unless the body jumps where the walker
    would pick it up, it is shown on after the walker's pickup, and sighted where walking never
    sees it.)"""
    import re

    start, end = (70.9, 597.5), (88.9, 615.5)            # z - x = 526.6 along the way
    drawing = (f'<DrawItem x="80" y="{GROUND_Y}" z="606" type="apple"/>'       # z - x = 526: 0.42 off
               f'<DrawItem x="83" y="{GROUND_Y}" z="615" type="bone"/>')       # z - x = 532: 2.8 off
    shown, held = {}, {}
    for motion in MOTIONS:
        cfg = config(motion, astar="ours")
        xml = mission_factory(world, cfg, map_name="low", seed=SEED)(start)
        xml = re.sub(r"<Draw(Item|Block) [^>]*/>", "", xml)
        xml = xml.replace("</DrawingDecorator>", drawing + "</DrawingDecorator>", 1)
        ticks: dict[str, list[int]] = {"apple": [], "bone": []}
        with client_for(mock, cfg) as client:
            body = Body(client, client.start_mission(xml),
                        lambda o: [ticks[e.name].append(o.total_time) for e in o.items_in("item_obs")
                                   if e.name in ticks])
            leg = navigator(world, cfg).walk_to(body, end)
            assert leg.outcome == "reached", (motion, leg)
            if motion == "teleport":
                body.walker.finish()                           # the body where the walker is
            held[motion] = {s.item for s in body.obs.held()}
        shown[motion] = {name: (min(t), max(t)) for name, t in ticks.items() if t}
    assert shown["continuous"] == shown["teleport"]
    assert set(shown["continuous"]) == {"apple", "bone"}
    (_, apple_gone), (_, bone_gone) = shown["continuous"]["apple"], shown["continuous"]["bone"]
    assert apple_gone < bone_gone                          # the apple went first: picked up on the way
    assert "apple" in held["continuous"] and held["continuous"] == held["teleport"]
