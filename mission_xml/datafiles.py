"""Numbers from the data files and map.xlsx, as the mission layer reads them.

(The project's YAML data files are read with :func:`clt_world.files.load_data`.)
"""

from __future__ import annotations

from typing import Any

from clt_world import DataError


def whole_number(value: Any, where: str) -> int:
    """An integer from a data file or map.xlsx (which stores whole numbers as floats)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value):
        raise DataError(f"{where}: {value!r} is not a whole number")
    return int(value)
