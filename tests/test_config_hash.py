"""config_hash covers every key that decides a trial's outcome: each key of the schema, changed on
its own, changes the hash unless the schema marks it neutral, and a neutral one never does."""

from __future__ import annotations

import dataclasses
import types
import typing
from pathlib import Path
from typing import Annotated, Any, Literal

import pytest

from harness.config import Config, ConfigError, RESULT_NEUTRAL_KEYS, config_from_mapping, config_hash, neutral_keys
from harness.config import with_overrides
from harness.registry import Registry

#: The keys reviewed as outcome-neutral. Marking another key neutral (leaving it out of the hash, so
#: two conditions differing only there would share results) must change this list in review too.
REVIEWED_NEUTRAL = {
    "name", "grid", "experiment", "data.clt_dir", "data.verify_checksums", "knowledge.cache",
    "knowledge.vectors_cache", "knowledge.vectors_path", "knowledge.dump", "knowledge.requests_per_hour",
    "knowledge.requests_per_minute", "knowledge.timeout_s", "knowledge.max_attempts", "knowledge.max_wait_s",
    "knowledge.offline", "backend.malmo", "backend.connect_timeout_s", "backend.read_timeout_s",
    "backend.start_timeout_s",
    "backend.mock_spin_us",          # how the mock waits for a request, not what its world does
    "plugins"}                       # which modules register names: a trial's own names key it (and a
                                     # plugin cannot re-register a name another module registered)

#: Keys that are valid only beside another (checked together): set on both sides of a comparison.
COMPANIONS = {"knowledge.vectors": {"vectors_path": "/nowhere/numberbatch-en-19.08.txt.gz"},
              "mission.world": {"world_file": "saved/town"}}


def leaf_keys(cls: type = Config, prefix: str = "") -> list[tuple[str, dataclasses.Field, Any]]:
    """(dotted key, field, type) of every key of the schema, sections walked into."""
    hints = typing.get_type_hints(cls, include_extras=True)
    out = []
    for f in dataclasses.fields(cls):
        if f.metadata.get("internal"):
            continue
        key = f"{prefix}.{f.name}" if prefix else f.name
        if dataclasses.is_dataclass(hints[f.name]):
            out.extend(leaf_keys(hints[f.name], key))
        else:
            out.append((key, f, hints[f.name]))
    return out


def alternatives(tp: Any, value: Any) -> list[Any]:
    """Values of type ``tp`` other than ``value``, most ordinary first (the loader checks ranges)."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        inner = [a for a in args if a is not type(None)][0]
        return ([None] if value is not None else []) + alternatives(inner, value)
    if origin is Literal:
        return [a for a in args if a != value]
    if origin is Annotated and isinstance(args[1], Registry):      # a registered name: another one
        return [name for name in args[1].names() if name != value]
    if origin is tuple:
        if typing.get_origin(args[0]) in (Literal, Annotated):
            return [list(value[:1]) if len(value) > 1 else [a for a in alternatives(args[0], None) if a not in value][:1]]
        if value:
            return [[alt, *value[1:]] for alt in alternatives(args[0], value[0])] + [list(value) * 2]
        return [[alt] for alt in alternatives(args[0], None)]
    if tp is bool:
        return [not value]
    if tp is int:
        base = 0 if value is None else value
        return [base + 1, base - 1, base + 2]
    if tp is float:
        base = 0.0 if value is None else value
        return [base + 0.25, base - 0.25, base * 2 + 1, base / 2]
    if tp is str:
        return ["https://elsewhere.example", "127.0.0.1:9100", "other"]
    if tp is Path:
        return ["/elsewhere/file"]
    raise AssertionError(f"no alternative values for type {tp!r}: teach this test the new type")


def changed(base: Config, key: str, value: Any) -> Config | None:
    section, _, name = key.partition(".")
    try:
        if not name:
            return dataclasses.replace(base, **{section: value})
        return with_overrides(base, **{section: {name: value, **COMPANIONS.get(key, {})}})
    except ConfigError:
        return None


def base_for(key: str) -> Config:
    section, _, name = key.partition(".")
    companions = COMPANIONS.get(key)
    return config_from_mapping({section: companions} if companions else {})


def test_the_schema_marks_exactly_the_reviewed_keys_neutral():
    assert neutral_keys() == RESULT_NEUTRAL_KEYS == REVIEWED_NEUTRAL


@pytest.mark.parametrize("key, f, tp", leaf_keys(), ids=[k for k, _, _ in leaf_keys()])
def test_every_key_changes_the_hash_unless_it_is_neutral(key, f, tp):
    base = base_for(key)
    section, _, name = key.partition(".")
    current = getattr(getattr(base, section), name) if name else getattr(base, section)
    for value in alternatives(tp, current):
        other = changed(base, key, value)
        if other is not None:
            break
    else:
        raise AssertionError(f"{key}: none of the alternative values {alternatives(tp, current)} is valid")
    got = getattr(getattr(other, section), name) if name else getattr(other, section)
    assert got != current, (key, value)
    neutral = key in RESULT_NEUTRAL_KEYS or section in RESULT_NEUTRAL_KEYS
    if neutral:
        assert config_hash(other) == config_hash(base), f"{key} is neutral but changes the hash"
    else:
        assert config_hash(other) != config_hash(base), f"{key} decides outcomes but is left out of the hash"



def test_the_hash_is_of_the_canonical_json_so_stored_results_are_found_again():
    # the serialisation is part of every stored trial's key: compact, keys sorted, UTF-8
    import hashlib
    import json

    from harness.config import resolved_settings

    cfg = config_from_mapping({"name": "ö", "agent": {"search_seconds": 30.0}})
    settings = resolved_settings(cfg)
    for key in RESULT_NEUTRAL_KEYS:
        section, _, name = key.partition(".")
        settings[section].pop(name) if name else settings.pop(section)
    text = json.dumps(settings, sort_keys=True, separators=(",", ":"))
    assert config_hash(cfg) == hashlib.sha256(text.encode("utf-8")).hexdigest()
    assert "agent" in settings and "grid" not in settings and "clt_dir" not in settings["data"]
