"""``clt data ...``: inspect the authors' data files."""

from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path
from typing import NoReturn

from clt_world.files import DataError
from harness.config import Config, ConfigError, load_config
from harness.registry import MAPS


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("data", help="inspect the authors' data files")
    dsub = p.add_subparsers(dest="data_command", metavar="ACTION", required=True)
    check = dsub.add_parser("check", help="verify checksums and summarise items, locations and maze")
    check.add_argument("dir", nargs="?", type=Path, help="data directory (default: from --config, CLT_DATA)")
    check.add_argument("--config", type=Path, help="config file whose data.clt_dir to use")
    check.set_defaults(func=run_check)
    fetch = dsub.add_parser("fetch", help="download and verify a large data file (needs internet)")
    fetch.add_argument("what", choices=("numberbatch",), help="numberbatch: ConceptNet Numberbatch 19.08 English")
    fetch.add_argument("--url", help="where to download from (default: ConceptNet's published file)")
    fetch.add_argument("--dest", type=Path, help="where to save it (default: .cache/numberbatch-en-19.08.txt.gz)")
    fetch.set_defaults(func=run_fetch)


def data_dir(args: argparse.Namespace) -> Path:
    if getattr(args, "dir", None):
        return args.dir
    cfg = load_config(args.config) if getattr(args, "config", None) else Config()
    return cfg.clt_dir


def run_check(args: argparse.Namespace) -> int:
    from clt_world import load_world
    from clt_world.files import check_files, expected_digests
    from clt_world.malmo_types import rejected_types

    directory = data_dir(args).resolve()
    problems: list[str] = []
    if not directory.is_dir():
        raise DataError(f"data directory {directory}: not a directory; give the folder holding truth.xlsx, "
                        "map.xlsx, maze.xlsx and conceptnet.xlsx (or set CLT_DATA)")
    print(f"data directory: {directory}")
    _, source = expected_digests(directory)
    print(f"checksums (expected digests from {source}):")
    for st in check_files(directory):
        state = "ok" if st.ok else ("MISSING" if st.actual is None else f"MISMATCH (file is {st.actual[:16]}...)")
        print(f"  {st.name:<16} {st.expected[:16]}...  {state}")
        if not st.ok:
            problems.append(f"{st.name}: {state}")
    if problems:
        _failed(directory, problems)

    try:
        world = load_world(directory)
    except DataError as exc:
        _failed(directory, [str(exc)])
    items = world.items.items_in_order
    draws = Counter(it.draw for it in items)
    print(f"items: {len(items)} ({draws['item']} DrawItem, {draws['block']} DrawBlock), "
          f"{len(world.items.malmo_types)} Malmo types")
    methods = Counter(it.method for it in items)
    print("  by method: " + ", ".join(f"{m} {n}" for m, n in methods.most_common()))
    shared = sum(1 for t in world.items.malmo_types if len(world.items.names_of_type(t)) > 1)
    print(f"  Malmo types shared by several display names: {shared}")
    try:
        rejected = rejected_types(world.items)
        print(f"  Malmo 0.37 would reject {len(rejected)}: "
              + ("; ".join(f"{r.name} ({r.malmo_type}): {r.reason}" for r in rejected) or "none"))
        if rejected:
            print("    the harness leaves these out of every mission (never drawn), so a plan that needs one "
                  "can only fail to find it")
    except DataError as exc:
        problems.append(f"Malmo type check not done: {exc}")

    town = world.town
    counts = ", ".join(f"{m} {len(town.locations(m))}" for m in MAPS.names())
    e = town.extent
    print(f"locations: {counts}; extent x {e.xmin:g}..{e.xmax:g}, z {e.zmin:g}..{e.zmax:g}")
    for m in MAPS:
        names = {loc.name for loc in town.locations(m.name)}
        stray = sorted({it.survey_location(m.set) for it in items} - names)
        if stray:
            problems.append(f"survey locations not on the {m.name} map: {', '.join(stray)}")

    maze = world.maze
    rows, cols = maze.shape
    dx, dz = maze.cell_size
    n_components = int(world.paths.components.max())
    print(f"maze: {rows} x {cols} cells of {dx:.2f} x {dz:.2f} blocks, {len(maze.free_cells)} free, "
          f"{n_components} connected component(s)")
    for loc in town.all_locations:
        for label, point in loc.search_points():
            if not maze.is_free(maze.cell_of(*point)):
                problems.append(f"{loc.name} {label} point {point} lies in a blocked maze cell")
    if problems:
        _failed(directory, problems)
    print("all checks passed")
    return 0


def _failed(directory: Path, problems: list[str]) -> NoReturn:
    """List the problems on stdout; the one error line says how many (exit code for data)."""
    print("PROBLEMS:\n  " + "\n  ".join(problems))
    raise DataError(f"data directory {directory}: {len(problems)} problem(s), listed above; first: {problems[0]}")


def run_fetch(args: argparse.Namespace) -> int:
    from harness.commands.arguments import writable
    from harness.knowledge.download import NUMBERBATCH_URL, fetch

    url = args.url or NUMBERBATCH_URL
    dest = args.dest or Path(".cache") / "numberbatch-en-19.08.txt.gz"
    if not url.startswith(("http://", "https://")):
        raise ConfigError(f"--url: {url!r} is not an http(s) URL")
    writable(dest, "--dest")
    print(f"downloading {url}\n  to {dest}")
    path = fetch(url, dest)
    print(f"saved and verified {path}\n  use it with knowledge: {{vectors: numberbatch, vectors_path: {path.resolve()}}}")
    return 0
