"""MissionInit XML -> a MissionSpec: the parts of a Malmo mission the mock acts on.

Two kinds of failure, as the MalmoEnv server distinguishes them:
- ``NotAMission``: the bytes are not XML, or the root is not Malmo's ``<MissionInit>``. That is
  not the protocol, so the session closes the connection.
- ``MissionRefused``: a well-formed MissionInit that Malmo would not run (schema-invalid, missing
  sections) or that the mock cannot (a FileWorldGenerator, turn scheduling, no VideoProducer).
  The session answers "not started" (0) and keeps the connection, as Malmo does.
When ``MALMO_XSD_PATH`` names Malmo's schema folder, the document is also validated against
``MissionInit.xsd``, as Malmo validates it before it starts anything.
"""

from __future__ import annotations

import hashlib
import logging
import math
import os
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from lxml import etree

NS = "http://ProjectMalmo.microsoft.com"
_Q = "{" + NS + "}"
log = logging.getLogger("mock_minecraft.mission")


class NotAMission(ValueError):
    """Not a MissionInit document at all: the connection is closed."""


class MissionRefused(ValueError):
    """A MissionInit the mock will not start: the started flag is 0."""


@dataclass(frozen=True)
class Handler:
    """One XML element of a handler section, namespace stripped: tag, attributes, children."""
    tag: str
    attrs: dict[str, str]
    children: tuple["Handler", ...] = ()
    text: str = ""

    def child(self, tag: str) -> "Handler | None":
        return next((c for c in self.children if c.tag == tag), None)

    def all(self, tag: str) -> list["Handler"]:
        return [c for c in self.children if c.tag == tag]

    def number(self, name: str, default: float | None = None) -> float:
        value = self.attrs.get(name)
        if value is None:
            if default is None:
                raise MissionRefused(f"<{self.tag}> needs attribute {name}")
            return default
        try:
            number = float(value)
        except ValueError:
            number = math.nan
        if not math.isfinite(number):            # xs:decimal has no NaN or INF
            raise MissionRefused(f"<{self.tag} {name}={value!r}> is not a number")
        return number

    def integer(self, name: str, default: int | None = None) -> int:
        return int(self.number(name, None if default is None else float(default)))

    def flag(self, name: str, default: bool) -> bool:
        value = self.attrs.get(name)
        return default if value is None else value.strip() in ("true", "1")


@dataclass(frozen=True)
class Placement:
    x: float
    y: float
    z: float
    yaw: float = 0.0
    pitch: float = 0.0


@dataclass(frozen=True)
class AgentSpec:
    name: str
    mode: str
    placement: Placement | None
    inventory: tuple[Handler, ...]
    #: AgentHandlers children in document order (producers run in this order).
    handlers: tuple[Handler, ...]
    video: tuple[int, int, int]          # width, height, depth (3, or 4 with want_depth)

    def handler(self, tag: str) -> Handler | None:
        return next((h for h in self.handlers if h.tag == tag), None)


@dataclass(frozen=True)
class MissionSpec:
    summary: str
    experiment_uid: str
    role: int
    ms_per_tick: int
    start_time: int | None
    time_passes: bool
    generator: Handler
    #: The draw objects of every DrawingDecorator, in document order.
    drawing: tuple[Handler, ...]
    server_quits: tuple[Handler, ...]
    agent: AgentSpec
    agent_count: int
    #: Every child of ServerHandlers, in document order.
    server_handlers: tuple[Handler, ...] = field(default=())
    #: A digest of the world-defining XML (the generator and the DrawingDecorators): missions
    #: with the same key draw the same world.
    world_key: str | None = None


def _strip(tag: object) -> str:
    return tag[len(_Q):] if isinstance(tag, str) and tag.startswith(_Q) else str(tag)


#: DrawingDecorators already read, by the digest of their XML: a trial's missions repeat them.
_DRAWINGS: OrderedDict[str, Handler] = OrderedDict()
_DRAWINGS_MAX = 8
_DRAWINGS_LOCK = threading.Lock()


def _digest(element: etree._Element) -> str:
    return hashlib.sha256(etree.tostring(element, with_tail=False)).hexdigest()


def _tree(element: etree._Element, digests: list[bytes] | None = None,
          known: dict[etree._Element, str] | None = None) -> Handler:
    """The element as Handlers. World-defining elements (the generator, the DrawingDecorators)
    have their XML's digest appended to ``digests`` (from ``known`` when worked out already); a
    DrawingDecorator read before is reused."""
    if digests is not None and isinstance(element.tag, str) and (
            element.tag == _Q + "DrawingDecorator" or element.tag.endswith("Generator")):
        digest = (known or {}).get(element) or _digest(element)
        digests.append(digest.encode())
        if element.tag == _Q + "DrawingDecorator":
            with _DRAWINGS_LOCK:
                known = _DRAWINGS.get(digest)
                if known is not None:
                    _DRAWINGS.move_to_end(digest)
                    return known
            handler = _tree(element)
            with _DRAWINGS_LOCK:
                _DRAWINGS[digest] = handler
                while len(_DRAWINGS) > _DRAWINGS_MAX:
                    _DRAWINGS.popitem(last=False)
            return handler
    children = tuple(_tree(c, digests, known) for c in element if isinstance(c.tag, str))
    # A comment or processing instruction splits an element's text into several text nodes
    # (element.text is only the first): join them, as an XML reader's string value does.
    text = element.text or ""
    if len(element) and not children:
        text += "".join(c.tail or "" for c in element)
    return Handler(_strip(element.tag), dict(element.attrib), children, text.strip())


def schema_path_problem() -> str | None:
    """Why ``MALMO_XSD_PATH`` cannot be used, when it is set (None when unset or usable)."""
    directory = os.environ.get("MALMO_XSD_PATH")
    if directory and not (Path(directory) / "MissionInit.xsd").is_file():
        return (f"MALMO_XSD_PATH={directory!r}: no MissionInit.xsd there; point it at Malmo's Schemas folder, "
                "or unset it to run without schema validation")
    return None


@lru_cache(maxsize=4)
def _schema(directory: str) -> etree.XMLSchema | None:
    path = Path(directory) / "MissionInit.xsd"
    if not path.is_file():
        log.warning("MALMO_XSD_PATH=%s has no MissionInit.xsd; schema validation is off", directory)
        return None
    return etree.XMLSchema(etree.parse(str(path)))


#: One XMLSchema serves every connection, and its error_log belongs to the schema, not to a call:
#: validating and reading the error must not interleave with another thread's validation.
_SCHEMA_LOCK = threading.Lock()
#: (schema folder, digest) of the DrawingDecorators of missions that validated (guarded by _SCHEMA_LOCK).
_VALID_DRAWINGS: OrderedDict[tuple[str, str], None] = OrderedDict()


def _validate_schema(root: etree._Element, decorators: dict[etree._Element, str]) -> None:
    """Validate as Malmo does, the whole MissionInit. A DrawingDecorator (most of a town's
    mission) already seen in a mission that validated stands in with its first draw object only:
    the schemas have no identity constraints, so an element's validity depends on its own subtree
    alone, and the answer is the same at a fraction of the cost. (``decorators``: the digest of
    each DrawingDecorator.)"""
    directory = os.environ.get("MALMO_XSD_PATH")
    if not directory:
        return
    schema = _schema(directory)
    if schema is None:
        return
    with _SCHEMA_LOCK:
        trimmed = []
        for deco, digest in decorators.items():
            children = list(deco)
            first = next((c for c in children if isinstance(c.tag, str)), None)
            if (directory, digest) in _VALID_DRAWINGS and first is not None and len(children) > 1:
                _VALID_DRAWINGS.move_to_end((directory, digest))
                deco[:] = [first]
                trimmed.append((deco, children))
        try:
            valid = schema.validate(root)
        finally:
            for deco, children in trimmed:
                deco[:] = children
        if valid:
            for digest in decorators.values():
                _VALID_DRAWINGS[(directory, digest)] = None
            while len(_VALID_DRAWINGS) > _DRAWINGS_MAX:
                _VALID_DRAWINGS.popitem(last=False)
            return
        error = schema.error_log.last_error
        where = f"line {error.line}: {error.message}" if error is not None else "no details given"
    raise MissionRefused(f"the mission does not validate against Malmo's schema: {where}")


def _need(parent: Handler, tag: str) -> Handler:
    found = parent.child(tag)
    if found is None:
        raise MissionRefused(f"<{parent.tag}> has no <{tag}>")
    return found


def parse_mission_init(xml: bytes, role: int) -> MissionSpec:
    """Parse and check a MissionInit document for agent ``role``."""
    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=True)
    try:
        root = etree.fromstring(xml, parser)
    except etree.XMLSyntaxError as exc:
        raise NotAMission(f"the MissionInit is not well-formed XML: {exc}") from None
    if root.tag != _Q + "MissionInit":
        raise NotAMission(f"the document's root is {root.tag!r}, not {{{NS}}}MissionInit")
    decorators = {d: _digest(d) for d in root.iter(_Q + "DrawingDecorator")}
    _validate_schema(root, decorators)
    digests: list[bytes] = []
    init = _tree(root, digests, decorators)
    world_key = hashlib.sha256(b"".join(digests)).hexdigest()
    mission = _need(init, "Mission")
    for tag in ("ExperimentUID", "ClientRole", "ClientAgentConnection"):
        _need(init, tag)
    server = _need(_need(mission, "ServerSection"), "ServerHandlers")
    agents = mission.all("AgentSection")
    if not agents:
        raise MissionRefused("the mission has no <AgentSection>")
    if not 0 <= role < len(agents):
        raise MissionRefused(f"role {role} but the mission has {len(agents)} agent section(s)")

    generators = [h for h in server.children if h.tag.endswith("Generator")]
    if not generators:
        raise MissionRefused("<ServerHandlers> has no world generator")
    generator = generators[0]
    if generator.tag == "FileWorldGenerator":
        raise MissionRefused(f"FileWorldGenerator (src={generator.attrs.get('src', '')!r}): the mock cannot load saved worlds")

    drawing = tuple(obj for deco in server.all("DrawingDecorator") for obj in deco.children)
    quits = tuple(h for h in server.children if h.tag.startswith("ServerQuit"))

    mod = mission.child("ModSettings")
    ms_per_tick = 50
    if mod is not None and mod.child("MsPerTick") is not None:
        ms_per_tick = _int_text(mod.child("MsPerTick"))
    start_time, time_passes = None, True
    conditions = _need(mission, "ServerSection").child("ServerInitialConditions")
    time = conditions.child("Time") if conditions is not None else None
    if time is not None:
        if time.child("StartTime") is not None:
            start_time = _int_text(time.child("StartTime"))
        if time.child("AllowPassageOfTime") is not None:
            time_passes = time.child("AllowPassageOfTime").text in ("true", "1")

    about = mission.child("About")
    summary = about.child("Summary").text if about is not None and about.child("Summary") is not None else ""
    uid = init.child("ExperimentUID").text
    return MissionSpec(summary=summary, experiment_uid=uid, role=role, ms_per_tick=ms_per_tick,
                       start_time=start_time, time_passes=time_passes, generator=generator,
                       drawing=drawing, server_quits=quits, agent=_agent(agents[role]),
                       agent_count=len(agents), server_handlers=server.children, world_key=world_key)



def _int_text(element: Handler) -> int:
    try:
        return int(element.text)
    except ValueError:
        raise MissionRefused(f"<{element.tag}>{element.text}</{element.tag}> is not an integer") from None


def _agent(section: Handler) -> AgentSpec:
    name = _need(section, "Name").text
    start = _need(section, "AgentStart")
    handlers = _need(section, "AgentHandlers")
    if handlers.child("TurnBasedCommands") is not None:
        raise MissionRefused("TurnBasedCommands: the mock has no turn scheduler")
    video = handlers.child("VideoProducer")
    if video is None:
        raise MissionRefused("no <VideoProducer>: MalmoEnv steps on video frames, so it needs one")
    try:
        size = (int(_need(video, "Width").text), int(_need(video, "Height").text))
    except ValueError:
        raise MissionRefused("<VideoProducer> Width/Height are not integers") from None
    depth = 4 if video.flag("want_depth", False) else 3
    placement = None
    spot = start.child("Placement")
    if spot is not None:
        placement = Placement(spot.number("x"), spot.number("y"), spot.number("z"),
                              spot.number("yaw", 0.0), spot.number("pitch", 0.0))
    inventory = start.child("Inventory")
    return AgentSpec(name=name, mode=section.attrs.get("mode", "Survival"), placement=placement,
                     inventory=inventory.children if inventory is not None else (),
                     handlers=handlers.children, video=(size[0], size[1], depth))
