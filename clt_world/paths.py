"""Where the files the package reads are: its own data, shipped inside it, and the authors' data and
Malmo's schemas, which are not ours to ship.

The project's data files (``clt_world/data``: palette, exit markers, hazards, item variants, the
paper's numbers, the digests of the authors' files...) are package data, found with
:mod:`importlib.resources`, so an installed ``clt`` reads the same files as a checkout. The authors'
files and Malmo's schemas are named by ``CLT_DATA`` / ``MALMO_XSD_PATH`` (or the config); only a
source checkout falls back to the ``shared`` folder beside it.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def package_dir(package: str, *parts: str) -> Path:
    """A folder inside an installed package, as a file-system path (the package is installed
    unzipped, as pip installs it)."""
    found = resources.files(package).joinpath(*parts)
    if not isinstance(found, Path):
        raise RuntimeError(f"{package}: installed as {type(found).__name__}, not as files; "
                           "install it with pip (unzipped) to read its data")
    return found


#: The project's own data files, shipped in this package.
PROJECT_DATA = package_dir("clt_world", "data")


def source_checkout() -> Path | None:
    """The source checkout the packages run from (``pyproject.toml`` beside them), or None when
    they are installed."""
    root = Path(__file__).resolve().parent.parent
    return root if (root / "pyproject.toml").is_file() and (root / "harness").is_dir() else None


def beside_checkout(*parts: str) -> Path | None:
    """``../shared/<parts>`` next to a source checkout (where the team keeps the authors' data and
    Malmo); None when installed, where it must be given by environment variable or config."""
    root = source_checkout()
    return root.parent.joinpath("shared", *parts) if root is not None else None
