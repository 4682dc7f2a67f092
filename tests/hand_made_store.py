"""A hand-made relation store whose answers for boat and door are those of conceptnet.xlsx."""

from __future__ import annotations

from harness.knowledge.store import AT_LOCATION, RELATED_TO, Edge


def at(start, label):
    return Edge(AT_LOCATION, start, "/c/en/" + label.replace(" ", "_"), label)


def rel(start, end):
    return Edge(RELATED_TO, start, end, end.rsplit("/", 1)[1])


# A hand-made store whose answers for boat and door are those of conceptnet.xlsx: labels with
# determiners, locations off the map, locations repeated at later hops, a RelatedTo edge stored
# the other way round, and a third hop that must not count.
HAND_MADE = [
    at("/c/en/boat", "a lake"), at("/c/en/boat", "ocean"),
    rel("/c/en/sail", "/c/en/boat"),                               # RelatedTo stored reversed
    *(at("/c/en/sail", x) for x in ("the kitchen", "church", "bedroom", "an office", "lake")),
    rel("/c/en/sail", "/c/en/wind"),
    *(at("/c/en/wind", x) for x in ("house", "hospital", "store", "museum", "library", "restaurant",
                                    "post office", "garden", "farm", "school", "church")),
    rel("/c/en/wind", "/c/en/storm"), at("/c/en/storm", "brewery"),  # three hops from boat
    *(at("/c/en/door", x) for x in ("library", "office", "school")),
    rel("/c/en/door", "/c/en/doorway"),
    *(at("/c/en/doorway", x) for x in ("house", "garden", "your bedroom")),
    rel("/c/en/doorway", "/c/en/window"),
    *(at("/c/en/window", x) for x in ("hospital", "store", "kitchen", "church", "lake", "landfill",
                                      "post office", "restaurant", "farm")),
]
