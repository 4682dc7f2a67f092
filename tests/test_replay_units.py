"""What the replay compares between a recorded and a replayed observation, without a game: the
position within the tolerance, the sightings per range and grid (the agent left out), the
inventory, and how each difference is told."""

from __future__ import annotations

import pytest

from harness.malmo.replay import compare, inventory, position, position_error, sightings

NAMES = (("block_obs",), ("item_obs",))      # (grids, NearbyEntities ranges)


def obs(x=1.0, y=4.0, z=2.0, items=(), blocks=(), slots=()) -> dict:
    out = {"Name": "Agent", "XPos": x, "YPos": y, "ZPos": z, "block_obs": list(blocks),
           "item_obs": [{"name": "Agent", "x": x, "y": y, "z": z}, *({"name": n} for n in items)]}
    for i, (item, size) in enumerate(slots):
        out[f"InventorySlot_{i}_item"], out[f"InventorySlot_{i}_size"] = item, size
    return out


def test_identical_observations_do_not_differ():
    a = obs(items=["apple"], blocks=["stone", "air"], slots=[("apple", 1)])
    assert compare(a, dict(a), NAMES, 0.01) is None


def test_a_position_apart_by_more_than_the_tolerance_differs_and_says_how_far():
    assert position(obs(1.0, 4.0, 2.0)) == (1.0, 4.0, 2.0)
    assert position({"XPos": 1.0, "YPos": 4.0}) is None and position({"XPos": "x", "YPos": 1, "ZPos": 1}) is None
    assert position_error(obs(0.0, 4.0, 0.0), obs(3.0, 4.0, 4.0)) == 5.0
    assert position_error(obs(), {"Name": "Agent"}) == 0.0
    assert compare(obs(x=1.0), obs(x=1.25), NAMES, 0.25) is None          # at the tolerance: the same
    what, recorded, replayed = compare(obs(x=1.0), obs(x=1.5), NAMES, 0.25)
    assert what == "position"
    assert recorded == "(1.000, 4.000, 2.000)" and replayed == "(1.500, 4.000, 2.000), 0.500 blocks apart"


def test_a_position_on_one_side_only_differs():
    no_position = {"Name": "Agent", "block_obs": [], "item_obs": []}
    assert compare(obs(), no_position, NAMES, 1.0) == ("position", "(1.000, 4.000, 2.000)", "none")
    assert compare(no_position, obs(), NAMES, 1.0) == ("position", "none", "(1.000, 4.000, 2.000)")
    assert compare(no_position, dict(no_position), NAMES, 1.0) is None


def test_sightings_are_the_names_per_range_and_grid_without_the_agent():
    seen = sightings(obs(items=["bone", "apple", "apple"], blocks=["stone", "air", "stone"]), NAMES)
    assert seen == {"item_obs": ("apple", "bone"), "block_obs": ("air", "stone")}
    assert sightings({"Name": "Agent"}, NAMES) == {"item_obs": (), "block_obs": ()}


@pytest.mark.parametrize("recorded, replayed, told", [
    (obs(items=["apple"]), obs(), ("sightings", "item_obs has apple", "item_obs has nothing more")),
    (obs(), obs(items=["apple"]), ("sightings", "item_obs has nothing more", "item_obs has apple")),
    (obs(blocks=["stone"]), obs(blocks=["dirt"]), ("sightings", "block_obs has stone", "block_obs has dirt")),
    (obs(slots=[("apple", 2)]), obs(slots=[("apple", 1)]),
     ("inventory", "[('apple', 2)]", "[('apple', 1)]")),
])
def test_each_difference_is_told_as_what_and_both_sides(recorded, replayed, told):
    assert compare(recorded, replayed, NAMES, 0.01) == told


def test_the_inventory_is_its_non_empty_slots_in_order():
    assert inventory(obs(slots=[("apple", 2), ("air", 0), ("bone", 0), ("cake", 1)])) == (("apple", 2), ("cake", 1))


# ----------------------------------------------------------------------------- one mission re-sent

MISSION_XML = ('<?xml version="1.0"?><Mission xmlns="http://ProjectMalmo.microsoft.com"><AgentSection>'
               '<AgentHandlers><ObservationFromGrid><Grid name="block_obs"/></ObservationFromGrid>'
               '<ObservationFromNearbyEntities><Range name="item_obs"/></ObservationFromNearbyEntities>'
               '</AgentHandlers></AgentSection></Mission>')


class ScriptedClient:
    """Answers a replay from a list of (observation or None, done) per step; refuses to start when
    told to. Records what it was sent."""

    def __init__(self, first: dict, replies: list[tuple[dict | None, bool]], refuse: bool = False):
        self.first, self.replies, self.refuse = first, list(replies), refuse
        self.done, self.sent, self.quit = False, [], 0

    def start_mission(self, xml):
        from harness.malmo.client import MissionError
        from harness.malmo.observation import Observation

        if self.refuse:
            raise MissionError("the game said no")
        self.done = False
        return Observation(raw=self.first)

    def step(self, commands):
        from harness.malmo.client import StepResult
        from harness.malmo.observation import Observation

        self.sent.append(tuple(commands))
        obs, self.done = self.replies.pop(0)
        return StepResult(Observation(raw=obs or {}), obs is not None, self.done, 0.0)

    def quit_mission(self):
        self.quit += 1
        self.done = True


def mission(first: dict, steps: list[tuple[dict | None, bool]]):
    from harness.malmo.record import Mission, Step

    m = Mission(1, 2, MISSION_XML, "tok", "a:1", first)
    m.steps = [Step(i, 2 + i, (f"move {i}",), obs, 0.0, done, True) for i, (obs, done) in enumerate(steps, 1)]
    m.run = 1
    return m


def test_a_faithful_replay_resends_every_command_and_reports_the_worst_position_error():
    from harness.malmo.replay import replay_mission

    steps = [(obs(x=1.0), False), (None, False), (obs(x=2.0), True)]
    client = ScriptedClient(obs(x=0.0), [(obs(x=1.004), False), (None, False), (obs(x=2.001), True)])
    r = replay_mission(client, mission(obs(x=0.0), steps), tolerance=0.01)
    assert r.divergence is None and (r.mission, r.run, r.steps_recorded, r.steps_replayed) == (1, 1, 3, 3)
    assert r.max_position_error == pytest.approx(0.004)
    assert client.sent == [("move 1",), ("move 2",), ("move 3",)]


def test_the_first_divergence_stops_the_mission_and_names_its_step_and_line():
    from harness.malmo.replay import replay_mission

    steps = [(obs(x=1.0), False), (obs(x=2.0, items=["apple"]), False), (obs(x=3.0), False)]
    client = ScriptedClient(obs(x=0.0), [(obs(x=1.0), False), (obs(x=2.0), False), (obs(x=3.0), False)])
    r = replay_mission(client, mission(obs(x=0.0), steps), tolerance=0.01)
    assert r.steps_replayed == 2 and len(client.sent) == 2 and client.quit == 1
    d = r.divergence
    assert (d.step, d.line, d.what) == (2, 4, "sightings")
    assert (d.recorded, d.replayed) == ("item_obs has apple", "item_obs has nothing more")


def test_a_mission_that_ends_early_or_runs_on_diverges_at_that_step():
    from harness.malmo.replay import replay_mission

    steps = [(obs(), False), (obs(), False)]
    early = replay_mission(ScriptedClient(obs(), [(obs(), True)]), mission(obs(), steps), 0.01)
    assert early.divergence.what == "mission end" and early.divergence.step == 1
    assert (early.divergence.recorded, early.divergence.replayed) == ("the mission ran on", "the mission ended")
    assert early.steps_replayed == 1
    after = replay_mission(ScriptedClient(obs(), [(obs(), True), (obs(), False)]),
                           mission(obs(), [(obs(), True), (obs(), False)]), 0.01)
    assert after.divergence.what == "mission end" and after.divergence.step == 2 and after.steps_replayed == 1
    assert (after.divergence.recorded, after.divergence.replayed) == ("the mission ran on", "the mission had ended")
    on = replay_mission(ScriptedClient(obs(), [(obs(), False)]), mission(obs(), [(obs(), True)]), 0.01)
    assert (on.divergence.recorded, on.divergence.replayed) == ("the mission ended", "the mission ran on")


def test_a_refused_or_different_start_diverges_at_step_0():
    from harness.malmo.replay import replay_mission

    refused = replay_mission(ScriptedClient(obs(), [], refuse=True), mission(obs(), [(obs(), False)]), 0.01)
    assert (refused.divergence.step, refused.divergence.what, refused.steps_replayed) == (0, "start", 0)
    assert refused.divergence.replayed == "it did not: the game said no"
    moved = replay_mission(ScriptedClient(obs(x=5.0), []), mission(obs(x=0.0), [(obs(), False)]), 0.01)
    assert (moved.divergence.step, moved.divergence.line, moved.divergence.what) == (0, 2, "position")


def test_where_a_replay_diverges_is_told_by_line_and_the_error_counts_from_the_first_observation():
    from harness.malmo.replay import replay_mission

    refused = replay_mission(ScriptedClient(obs(), [], refuse=True), mission(obs(), [(obs(), False)]), 0.01)
    assert refused.divergence.line == 2 and refused.max_position_error == 0.0
    assert refused.divergence.recorded == "the mission started"
    moved = replay_mission(ScriptedClient(obs(x=5.0), []), mission(obs(x=0.0), [(obs(), False)]), 0.01)
    assert moved.steps_replayed == 0 and moved.max_position_error == 0.0
    early = replay_mission(ScriptedClient(obs(), [(obs(), True)]), mission(obs(), [(obs(), False), (obs(), False)]),
                           0.01)
    assert early.divergence.line == 3
    off_at_start = replay_mission(ScriptedClient(obs(x=1.006), [(obs(x=1.001), False)]),
                                  mission(obs(x=1.0), [(obs(x=1.0), False)]), 0.01)
    assert off_at_start.divergence is None and off_at_start.max_position_error == pytest.approx(0.006)


def test_a_fresh_replayed_observation_is_compared_even_where_none_was_recorded():
    from harness.malmo.replay import replay_mission

    r = replay_mission(ScriptedClient(obs(), [(obs(items=["apple"]), False)]), mission(obs(), [(None, False)]), 0.01)
    assert r.divergence is not None and r.divergence.what == "sightings" and r.divergence.step == 1
