"""Number and string formatting as Gson writes it, so the mock's JSON reads like Malmo's.

Java prints a ``double`` with ``Double.toString`` (``227.0``, ``0.5``, ``1.0E-4``) and a ``float``
with ``Float.toString`` (the shortest decimal that reads back as the same 32-bit float). Python's
``repr`` agrees with Java for doubles between 1e-3 and 1e7; outside that range Java writes its own
exponent form (``d.dddE-n``), which these helpers reproduce.
"""

from __future__ import annotations

import json
import math
import struct
from decimal import Decimal
from functools import lru_cache

_F32 = struct.Struct("<f")


def to_float32(value: float) -> float:
    """Round a Python float to the nearest 32-bit float, as Java's ``(float)`` cast does: a value
    beyond the float range becomes an infinity of its sign (``struct`` would raise instead)."""
    try:
        return _F32.unpack(_F32.pack(value))[0]
    except OverflowError:
        return math.copysign(math.inf, value)


def _special(value: float) -> str | None:
    if value == 0.0:
        return "-0.0" if math.copysign(1.0, value) < 0 else "0.0"
    if math.isnan(value):
        return "NaN"
    if math.isinf(value):
        return "Infinity" if value > 0 else "-Infinity"
    return None


def _java_layout(shortest: str, value: float) -> str:
    """Lay out the shortest round-trip digits the way Java's toString does."""
    if 1e-3 <= abs(value) < 1e7 and "e" not in shortest:       # %g wrote it plainly: as Java does
        return shortest if "." in shortest else shortest + ".0"
    number = Decimal(shortest)
    if 1e-3 <= abs(value) < 1e7:
        text = format(number, "f")
        return text if "." in text else text + ".0"
    sign, digits, exponent = number.as_tuple()
    digits_text = "".join(map(str, digits)).rstrip("0") or "0"
    power = len(digits) - 1 + int(exponent)
    return f"{'-' if sign else ''}{digits_text[0]}.{digits_text[1:] or '0'}E{power}"


def _scientific(shortest: str) -> str:
    """Java's ``d.dddE±n`` form of a shortest round-trip decimal (``repr``'s, with or without its
    own exponent): string work only, as a step writes a few of these (small motions) every tick."""
    sign = "-" if shortest[0] == "-" else ""
    body, _, exponent = shortest.lstrip("-").partition("e")
    whole, _, fraction = body.partition(".")
    digits = (whole + fraction).lstrip("0")
    power = len(whole) - 1 - (len(whole) + len(fraction) - len(digits)) + (int(exponent) if exponent else 0)
    digits = digits.rstrip("0") or "0"
    return f"{sign}{digits[0]}.{digits[1:] or '0'}E{power}"


def java_double(value: float) -> str:
    """``Double.toString(value)``."""
    if 1e-3 <= abs(value) < 1e7:
        return repr(value)
    return _special(value) or _scientific(repr(value))


def _shortest_float32(value: float) -> str:
    # %g drops trailing zeros, so the first precision from 6 up that reads back is (all but
    # always) the shortest; 6 digits suffice for most values, so this is usually one try.
    for precision in (6, 7, 8, 9):
        text = "%.*g" % (precision, value)
        if to_float32(float(text)) == value:
            return text
    return repr(value)


@lru_cache(maxsize=4096)
def java_float(value: float) -> str:
    """``Float.toString(value)`` for a value already rounded to 32 bits."""
    return _special(value) or _java_layout(_shortest_float32(value), value)


def json_string(text: str) -> str:
    """A JSON string literal with the escapes Gson's writer uses (non-ASCII kept as it is)."""
    return json.dumps(text, ensure_ascii=False).replace("\u2028", "\\u2028").replace("\u2029", "\\u2029")
