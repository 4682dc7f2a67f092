"""Reading the mission layer's data files (``data/*.yaml``): palette, hazards, exits, terrain.

Every problem is a :class:`~harness.world.DataError` naming the file, so a hand-edited file
that breaks is reported where it broke.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from harness import PROJECT_ROOT
from harness.world import DataError

DATA_DIR = PROJECT_ROOT / "data"


def load_data(name: str, required: tuple[str, ...] = ()) -> tuple[dict[str, Any], Path]:
    """The mapping in ``data/<name>`` (and its path), with ``required`` top-level keys checked."""
    path = DATA_DIR / name
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise DataError(f"{path}: missing (part of the project's data)") from None
    except yaml.YAMLError as exc:
        raise DataError(f"{path}: not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise DataError(f"{path}: should hold a mapping of keys")
    missing = [k for k in required if k not in data]
    if missing:
        raise DataError(f"{path}: missing key(s) {', '.join(missing)}")
    return data, path


def whole_number(value: Any, where: str) -> int:
    """An integer from a data file or map.xlsx (which stores whole numbers as floats)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value):
        raise DataError(f"{where}: {value!r} is not a whole number")
    return int(value)
