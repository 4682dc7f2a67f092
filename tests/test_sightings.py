"""From observations to located sightings, with shared Malmo types kept distinguishable."""

from __future__ import annotations

from harness.agent.sightings import SightingLog
from harness.malmo.observation import Entity, Observation


def obs(x, z, items=(), blocks=()):
    agent = Entity(name="Agent", x=x, y=4.0, z=z)
    return Observation(x=x, y=4.0, z=z, yaw=0.0, name="Agent",
                       entities={"item_obs": (agent, *items)}, grids={"block_obs": tuple(blocks)})


def test_dropped_item_colour_narrows_the_names(world):
    log = SightingLog(world.items, world.town, "low")
    house = world.town.location("house").middle
    log(obs(*house, items=[Entity("wool", house[0] + 1, 4.0, house[1], colour="ORANGE")]))
    assert log.has_seen("orange wool", "house")
    assert not log.has_seen("white wool")
    assert not log.has_seen("Agent")                 # the agent itself is not an item


def test_a_block_counts_for_every_name_it_may_be(world):
    log = SightingLog(world.items, world.town, "low")
    lake = world.town.location("lake").middle
    log(obs(*lake, blocks=["stained_glass", "double_stone_slab", ""]))
    assert all(log.has_seen(n, "lake") for n in world.items.names_of_type("stained_glass"))
    assert len([p for p in log.pairs() if p[1] == "lake"]) == 16     # scenery is not an item


def test_location_is_the_rectangle_grown_by_three(world):
    log = SightingLog(world.items, world.town, "low")
    r = world.town.location("church").rect
    log(obs(r.xmin - 2.5, (r.zmin + r.zmax) / 2, items=[Entity("apple", r.xmin - 2, 4.0, r.zmin + 3)]))
    log(obs(r.xmin - 4.0, (r.zmin + r.zmax) / 2, items=[Entity("bone", r.xmin - 4, 4.0, r.zmin + 3)]))
    assert log.has_seen("apple", "church")
    assert not log.has_seen("bone")                  # outside every location: not located, not kept


def test_locations_off_the_map_do_not_count(world):
    log = SightingLog(world.items, world.town, "low")
    farm = world.town.location("farm").middle         # the farm is added only on the medium map
    log(obs(*farm, items=[Entity("apple", farm[0], 4.0, farm[1])]))
    assert log.pairs() == ()


def test_identification_by_type_ignores_the_colour(world):
    log = SightingLog(world.items, world.town, "low", identification="type")
    house = world.town.location("house").middle
    log(obs(*house, items=[Entity("wool", house[0] + 1, 4.0, house[1], colour="ORANGE")]))
    assert log.has_seen("white wool", "house") and log.has_seen("orange wool", "house")
    assert len(world.items.names_of_type("spawn_egg")) > 1
    log(obs(*house, items=[Entity("spawn_egg", house[0], 4.0, house[1], variation="cow")]))
    assert log.has_seen("evoker spawn egg", "house")


def test_missed_on_arrival_counts_observations_inside_before_the_first_sighting(world):
    log = SightingLog(world.items, world.town, "low")
    church = world.town.location("church")
    outside = (church.rect.xmin - 10, church.rect.zmin - 10)
    apple = Entity("apple", church.middle[0], 4.0, church.middle[1])
    log(obs(*church.middle, items=[Entity("bone", church.middle[0], 4.0, church.middle[1])]))   # 1: bone
    since = log.observations
    log(obs(*outside))                                   # 2: not inside
    assert not log.missed_on_arrival("apple", "church", since)    # never inside since: no miss
    log(obs(*church.entrance))                           # 3: inside, apple not seen
    log(obs(*church.middle, items=[apple]))              # 4: apple seen
    assert log.first_inside("church", since) == 3 and log.first_seen[("apple", "church")] == 4
    assert log.missed_on_arrival("apple", "church", since)
    assert not log.missed_on_arrival("bone", "church", since)     # seen there before the search began
    assert log.missed_on_arrival("cake", "church", since)         # never seen there


def authors_get_loc(world, x, z):
    """The authors' rule, re-derived: the position rounded to whole blocks (half to even), every
    location of map.xlsx grown by 3 blocks (bounds included), the last one holding it wins."""
    x, z, found = round(x), round(z), None
    for loc in world.town.all_locations:
        r = loc.rect
        if r.xmin - 3 <= x <= r.xmax + 3 and r.zmin - 3 <= z <= r.zmax + 3:
            found = loc.name
    return found


def test_the_authors_lookup_is_the_last_of_all_18_locations(world):
    map_lookup = SightingLog(world.items, world.town, "medium")
    authors = SightingLog(world.items, world.town, "medium", lookup="authors")
    e = world.town.extent
    differ = 0
    for x in (e.xmin + 0.7 * i for i in range(int((e.xmax - e.xmin) / 0.7) + 1)):
        for z in (e.zmin + 0.7 * k for k in range(int((e.zmax - e.zmin) / 0.7) + 1)):
            loc = authors.location_of(x, z)
            assert (loc.name if loc else None) == authors_get_loc(world, x, z), (x, z)
            differ += loc != map_lookup.location_of(x, z)
    assert differ > 0
    # where the bedroom's and the kitchen's margins overlap, the kitchen (high map only) wins
    assert authors.location_of(145.0, 648.0).name == "kitchen"
    assert map_lookup.location_of(145.0, 648.0).name == "bedroom"
    # positions are rounded first: 133.6 is 134, the bedroom's margin, for the authors only
    assert authors.location_of(133.6, 648.0).name == "bedroom" and map_lookup.location_of(133.6, 648.0) is None


def test_a_sighting_in_overlapping_margins_goes_off_the_map_under_the_authors_lookup(world):
    here = (25.0, 751.0)          # the restaurant's margin and the hospital's (not on the low map)
    apple = Entity("apple", here[0], 4.0, here[1])
    logs = {lookup: SightingLog(world.items, world.town, "low", lookup=lookup) for lookup in ("map", "authors")}
    for log in logs.values():
        log(obs(*here, items=[apple]))
    assert logs["map"].pairs() == (("apple", "restaurant"),)
    assert logs["authors"].pairs() == (("apple", "hospital"),)     # kept, though off the map
    assert logs["authors"].first_inside("hospital", 0) == 1 and logs["authors"].first_inside("restaurant", 0) is None


def test_an_item_seen_on_the_first_observation_inside_was_not_missed(world):
    log = SightingLog(world.items, world.town, "low")
    church = world.town.location("church")
    since = log.observations
    log(obs(*church.entrance, items=[Entity("apple", church.entrance[0], 4.0, church.entrance[1])]))   # 1: seen
    log(obs(*church.middle))                             # 2: inside, nothing new
    assert log.first_inside("church", since) == log.first_seen[("apple", "church")] == 1
    assert not log.missed_on_arrival("apple", "church", since)
    assert log.missed_on_arrival("bone", "church", since)


def test_a_dropped_items_variation_narrows_the_names_unless_identified_by_type(world):
    house = world.town.location("house").middle
    planks = Entity("planks", house[0], 4.0, house[1], variation="birch")
    narrowed = SightingLog(world.items, world.town, "low")
    narrowed(obs(*house, items=[planks]))
    assert narrowed.has_seen("birch planks", "house") and not narrowed.has_seen("oak planks")
    by_type = SightingLog(world.items, world.town, "low", identification="type")
    by_type(obs(*house, items=[planks]))
    assert by_type.has_seen("birch planks", "house") and by_type.has_seen("oak planks", "house")


def test_has_seen_anywhere_or_at_one_location(world):
    log = SightingLog(world.items, world.town, "low")
    house = world.town.location("house").middle
    log(obs(*house, items=[Entity("apple", house[0], 4.0, house[1])]))
    assert log.has_seen("apple") and log.has_seen("apple", "house")
    assert not log.has_seen("apple", "church")
    assert not log.has_seen("bone") and not log.has_seen("bone", "house")
    assert log.pairs() == (("apple", "house"),)


def test_observations_without_a_position_or_a_grid_are_counted_and_nothing_else(world):
    log = SightingLog(world.items, world.town, "low")
    house = world.town.location("house").middle
    log(Observation(name="Agent", entities={"item_obs": (Entity("apple", house[0], 4.0, house[1]),)}))
    assert log.observations == 1 and log.pairs() == ()
    log(Observation(x=house[0], y=4.0, z=house[1], yaw=0.0, name="Agent",
                    entities={"item_obs": (Entity("apple", house[0], 4.0, house[1]),)}))   # no block grid
    assert log.observations == 2 and log.pairs() == (("apple", "house"),)
    assert log.first_inside("house", 0) == 2 and log.first_inside("church", 0) is None
    assert log.first_inside("house", 2) is None


def test_the_margin_around_a_location_is_the_logs_own(world):
    r = world.town.location("church").rect
    beside = (r.xmin - 2.0, (r.zmin + r.zmax) / 2)
    apple = [Entity("apple", beside[0], 4.0, beside[1])]
    tight = SightingLog(world.items, world.town, "low", margin=1.0)
    tight(obs(*beside, items=apple))
    assert tight.pairs() == ()
    wide = SightingLog(world.items, world.town, "low", margin=3.0)
    wide(obs(*beside, items=apple))
    assert wide.pairs() == (("apple", "church"),)


def test_an_unknown_identification_is_refused_by_name(world):
    import pytest

    with pytest.raises(ValueError, match=r"^identification 'colour' is not one of narrowed, type$"):
        SightingLog(world.items, world.town, "low", identification="colour")


def test_the_version_moves_with_each_new_sighting_only(world):
    """A search asks every tick whether its items are found, and works it out anew only when the
    log's version has moved: it must move with every new (item, location), and only then."""
    log = SightingLog(world.items, world.town, "low")
    house = world.town.location("house").middle
    apple = Entity("apple", house[0] + 1, 4.0, house[1])
    log(obs(*house))
    assert log.version == 0
    log(obs(*house, items=[apple]))
    assert log.version == 1 and log.has_seen("apple", "house")
    log(obs(*house, items=[apple]))                  # the same sighting again
    assert log.version == 1
    log(obs(*house, blocks=["stained_glass"]))       # 16 names at once
    assert log.version == 17


def test_a_grid_seen_again_names_the_same_blocks(world):
    """The names of the last grid's blocks are kept; a different grid, equal or not, is read anew."""
    log = SightingLog(world.items, world.town, "low")
    lake, house = world.town.location("lake").middle, world.town.location("house").middle
    log(obs(*lake, blocks=["stained_glass", "air"]))
    log(obs(*house, blocks=["stained_glass", "air"]))            # an equal grid, elsewhere
    assert log.has_seen("orange stained glass", "house")
    log(obs(*house, blocks=["air", "air"]))
    log(obs(*lake, blocks=["bookshelf", "air"]))
    assert log.has_seen("bookshelf", "lake") and not log.has_seen("bookshelf", "house")
