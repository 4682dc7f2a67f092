"""ConceptNet URIs: how a name becomes a concept, and how an unknown concept is trimmed.

Normalisation follows ConceptNet 5's ``standardized_concept_uri``: lower case, wordfreq's
tokenizer (ConceptNet's own), tokens joined by ``_``, the English stop words a/an/the dropped
and a leading "to" dropped, under the ``/c/en/`` prefix. Word-vector keys (Numberbatch)
additionally replace every digit by ``#`` in a term where two digits appear in a row; graph
URIs do not.

The authors mapped a Malmo type to a concept their vectors knew with ``get_uri``: when the
normalised name is unknown, trim it from the left, then from the right, until a known concept
is left. They trimmed characters (``acacia_boat`` -> ``cacia_boat`` -> ... -> ``boat``); the
default here trims whole words, the characters variant is kept for reproduction.
"""

from __future__ import annotations

import re
from collections.abc import Container
from typing import Literal

import wordfreq

PREFIX = "/c/en/"
STOP_WORDS = ("the", "a", "an")
DROP_FIRST = ("to",)
_DOUBLE_DIGIT = re.compile(r"[0-9][0-9]")
_DIGIT = re.compile(r"[0-9]")

TrimMode = Literal["words", "characters"]


def tokenize(text: str) -> list[str]:
    """ConceptNet's tokens for ``text`` (underscores count as spaces)."""
    return wordfreq.tokenize(text.replace("_", " "), "xx")


def english_filter(tokens: list[str]) -> list[str]:
    """Drop stop words and leading "to"s, unless nothing would be left."""
    kept = [t for t in tokens if t not in STOP_WORDS]
    while kept and kept[0] in DROP_FIRST:
        kept = kept[1:]
    return kept or tokens


def is_uri(text: str) -> bool:
    return text.startswith("/") and text.count("/") >= 2


def concept_uri(text: str) -> str:
    """The English graph concept for ``text`` (a URI is returned unchanged)."""
    if is_uri(text):
        return text
    return PREFIX + "_".join(english_filter(tokenize(text)))


def replace_numbers(text: str) -> str:
    """Every digit replaced by ``#`` when two digits appear in a row (word-vector keys)."""
    return _DIGIT.sub("#", text) if _DOUBLE_DIGIT.search(text) else text


def vector_uri(text: str) -> str:
    """The concept as word-vector files key it (``24 hours`` -> ``/c/en/##_hours``)."""
    return replace_numbers(concept_uri(text))


def strip_sense(uri: str) -> str:
    """``/c/en/dog/n/wn/animal`` -> ``/c/en/dog``."""
    parts = uri.split("/")
    return "/".join(parts[:4]) if len(parts) > 4 else uri


def language_of(uri: str) -> str | None:
    parts = uri.split("/")
    return parts[2] if len(parts) > 3 and parts[1] == "c" else None


def term_of(uri: str) -> str:
    """``/c/en/fishing_rod`` -> ``fishing_rod``."""
    return strip_sense(uri).split("/", 3)[3]


def label_of(uri: str) -> str:
    """A readable label from a URI: ``/c/en/post_office`` -> ``post office``."""
    return term_of(uri).replace("_", " ")


def _trim_words(term: str, known: Container[str]) -> str | None:
    words = term.split("_")
    candidates = [words[k:] for k in range(1, len(words))] + [words[:k] for k in range(len(words) - 1, 0, -1)]
    for cand in candidates:
        uri = PREFIX + "_".join(cand)
        if uri in known:
            return uri
    return None


def _trim_characters(term: str, known: Container[str]) -> str | None:
    """The authors' get_uri: drop characters from the left; only if that reaches the last
    character, drop them from the right instead. A one-character result never stands."""
    for k in range(1, len(term)):
        uri = PREFIX + term[k:]
        if uri in known:
            if k < len(term) - 1:
                return uri
            break
    for n in range(len(term) - 1, 1, -1):
        uri = PREFIX + term[:n]
        if uri in known:
            return uri
    return None


def trim_to_known(uri: str, known: Container[str], mode: TrimMode = "words") -> str | None:
    """``uri`` if known, else the first trimmed form that is known, else None."""
    if uri in known:
        return uri
    if not uri.startswith(PREFIX):
        raise ValueError(f"{uri!r} is not an English ConceptNet URI")
    term = uri[len(PREFIX):]
    if mode == "words":
        return _trim_words(term, known)
    if mode == "characters":
        return _trim_characters(term, known)
    raise ValueError(f"trim mode {mode!r} is not words or characters")


def known_concept(name: str, known: Container[str], mode: TrimMode = "words") -> str | None:
    """The concept the vectors know for an item name or Malmo type (the authors' get_uri)."""
    return trim_to_known(vector_uri(name), known, mode)
