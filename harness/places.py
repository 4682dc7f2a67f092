"""Where the harness keeps its own files when the config does not say: caches, results, and the
built-in experiment conditions.

In a source checkout the caches and results stay in the checkout (``.cache/``, ``results/``), as
the team has them; an installed package writes caches to the user's cache folder
(``$XDG_CACHE_HOME/clt-harness``, else ``~/.cache/clt-harness``) and results under the working
directory. The built-in conditions (``configs/*.yaml``) are package data.
"""

from __future__ import annotations

import os
from pathlib import Path

from clt_world.paths import beside_checkout, package_dir, source_checkout

#: The experiment conditions shipped with the package (the checkout's ``configs/``).
BUILTIN_CONFIGS = package_dir("harness", "configs")


def cache_dir() -> Path:
    """The folder of the harness's caches (ConceptNet answers, item vectors)."""
    checkout = source_checkout()
    if checkout is not None:
        return checkout / ".cache"
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "clt-harness"


def results_dir() -> Path:
    """The default results folder: the checkout's ``results/``, else ``results/`` under the
    working directory."""
    checkout = source_checkout()
    return (checkout if checkout is not None else Path.cwd()) / "results"


def authors_data_dir() -> Path | None:
    """In a source checkout, ``../shared/clt-planning``; installed, None (``CLT_DATA`` or
    ``data.clt_dir`` must name it)."""
    return beside_checkout("clt-planning")


def builtin_config(name: str) -> Path | None:
    """The built-in condition ``name`` (``paper_demo`` or ``paper_demo.yaml``), if there is one."""
    if not name or Path(name).name != name:
        return None
    path = BUILTIN_CONFIGS / (name if name.endswith(".yaml") else f"{name}.yaml")
    return path if path.is_file() else None


def builtin_config_names() -> list[str]:
    return sorted(p.stem for p in BUILTIN_CONFIGS.glob("*.yaml"))


def locate_config(path: Path) -> tuple[Path, Path | None]:
    """(the config file, the folder its relative paths count from; None: its own) for a path, or
    for the name of a built-in condition when no such path exists. Installed, a built-in's relative
    paths (``experiment.out: ../results/demo``) count from ``./configs``, as in a checkout run
    from the working directory, never from inside the package."""
    if path.exists():
        return path, None
    builtin = builtin_config(str(path))
    if builtin is None:
        return path, None
    return builtin, (None if source_checkout() is not None else Path.cwd() / "configs")
