"""Finding and verifying the authors' data files, and reading their xlsx sheets.

The four files (``truth.xlsx``, ``map.xlsx``, ``maze.xlsx``, ``conceptnet.xlsx``) are read
as their authors published them, from any directory. Before a file is used its SHA-256 is
compared with the ``SHA256SUMS`` beside it (or, when the directory has none, with the digests
the project records in ``clt_world/data/clt-planning.sha256``), so a corrupted or edited copy is refused
with its name, not silently used.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from clt_world.paths import PROJECT_DATA

DATA_FILES = ("truth.xlsx", "map.xlsx", "maze.xlsx", "conceptnet.xlsx")
KNOWN_DIGESTS = PROJECT_DATA / "clt-planning.sha256"


class DataError(RuntimeError):
    """A data file is missing, corrupted or not in the expected layout."""


def parse_sums(path: Path) -> dict[str, str]:
    """Read a ``sha256sum``-style file: ``<hex>  <name>`` per line, ``#`` comments."""
    sums: dict[str, str] = {}
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        parts = line.split()
        if len(parts) != 2 or len(parts[0]) != 64:
            raise DataError(f"{path}:{n}: expected '<sha256>  <file>', got {line!r}")
        sums[parts[1].lstrip("*")] = parts[0].lower()
    return sums


def sha256_of(path: Path) -> str:
    """SHA-256 of a file, hashed once per process while its size and mtime stay the same."""
    path = Path(path).resolve()
    st = path.stat()
    return _sha256(path, st.st_size, st.st_mtime_ns)


@lru_cache(maxsize=64)
def _sha256(path: Path, _size: int, _mtime: int) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


@dataclass(frozen=True)
class FileStatus:
    name: str
    path: Path
    expected: str
    actual: str | None  # None: the file is missing

    @property
    def ok(self) -> bool:
        return self.actual == self.expected


def expected_digests(directory: Path) -> tuple[dict[str, str], Path]:
    """The digests to check ``directory`` against, and the file they came from."""
    local = directory / "SHA256SUMS"
    source = local if local.is_file() else KNOWN_DIGESTS
    return parse_sums(source), source


def check_files(directory: Path) -> list[FileStatus]:
    """The checksum status of every data file in ``directory`` (no exception for bad files)."""
    sums, source = expected_digests(directory)
    out = []
    for name in DATA_FILES:
        if name not in sums:
            raise DataError(f"{source}: lists no digest for {name}")
        path = directory / name
        out.append(FileStatus(name, path, sums[name], sha256_of(path) if path.is_file() else None))
    return out


def data_file(directory: Path, name: str, verify: bool = True) -> Path:
    """The path of one data file, refused with a clear error if missing or corrupted."""
    directory = Path(directory)
    path = directory / name
    if not directory.is_dir():
        raise DataError(f"{directory}: data directory not found (set data.clt_dir in the config or CLT_DATA)")
    if not path.is_file():
        raise DataError(f"{path}: missing; the authors' data directory must hold {', '.join(DATA_FILES)}")
    if verify:
        _verify(path.resolve(), path.stat().st_mtime_ns, path.stat().st_size)
    return path


@lru_cache(maxsize=32)
def _verify(path: Path, _mtime: int, _size: int) -> None:
    sums, source = expected_digests(path.parent)
    expected = sums.get(path.name)
    if expected is None:
        raise DataError(f"{source}: lists no digest for {path.name}")
    actual = sha256_of(path)
    if actual != expected:
        raise DataError(
            f"{path}: SHA-256 {actual[:16]}... does not match {expected[:16]}... listed in {source}; "
            "the file is corrupted or not the authors' published version")


def read_sheet(path: Path, sheet: int = 0) -> list[tuple[Any, ...]]:
    """All rows of one sheet as tuples of cell values (formulas as their cached results)."""
    import openpyxl  # deferred: heavy import, only needed when data is read

    try:
        wb = openpyxl.load_workbook(path, read_only=True, data_only=True)
    except Exception as exc:  # openpyxl raises zipfile/KeyError/ValueError variants
        raise DataError(f"{path}: not a readable xlsx workbook ({type(exc).__name__}: {exc})") from None
    try:
        if sheet >= len(wb.worksheets):
            raise DataError(f"{path}: has no sheet number {sheet + 1}")
        return [tuple(row) for row in wb.worksheets[sheet].iter_rows(values_only=True)]
    finally:
        wb.close()


def header_rows(path: Path, required: tuple[str, ...], sheet: int = 0) -> list[dict[str, Any]]:
    """Rows of a sheet whose first row is a header, as dicts; checks the required columns."""
    rows = read_sheet(path, sheet)
    if not rows:
        raise DataError(f"{path}: the sheet is empty")
    header = [str(c).strip() if c is not None else "" for c in rows[0]]
    missing = [c for c in required if c not in header]
    if missing:
        raise DataError(f"{path}: missing column(s) {', '.join(missing)} in the header row")
    return [dict(zip(header, row)) for row in rows[1:]]


def load_data(name: str, required: tuple[str, ...] = ()) -> tuple[dict[str, Any], Path]:
    """The mapping in the project's data file ``<name>`` (in :data:`~clt_world.paths.PROJECT_DATA`)
    and its path, with ``required`` top-level keys checked; every problem is a :class:`DataError` naming the file."""
    path = PROJECT_DATA / name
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
