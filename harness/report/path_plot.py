"""Top-down pictures of the agent's path over the coarse maze and the labelled locations."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from clt_world import World
from harness.registry import MAPS

Point = tuple[float, float]


def town_axes(world: World, map_name: str, title: str = "", highlight: dict[str, str] | None = None) -> tuple[Any, Any]:
    """A figure with the maze, every location's rectangle (those on ``map_name`` in blue, the
    others grey, ``highlight``'s in its colour, drawn thicker) labelled where the labels do not
    overlap, and the exit markers; returns (figure, axes). :func:`save` adds the legend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Rectangle

    from mission_xml import exit_markers

    highlight = highlight or {}
    e = world.town.extent
    fig, ax = plt.subplots(figsize=(9, 8))
    ax.imshow(world.maze.blocked, cmap="Greys", extent=(e.xmin, e.xmax, e.zmax, e.zmin), alpha=0.6)
    on_map = {loc.name for loc in world.town.locations(map_name)}
    placed: list[tuple[float, float, float]] = []      # (x centre, z, half width) of the labels so far
    for loc in world.town.all_locations:
        r = loc.rect
        colour = highlight.get(loc.name, "tab:blue" if loc.name in on_map else "tab:gray")
        ax.add_patch(Rectangle((r.xmin, r.zmin), r.xmax - r.xmin, r.zmax - r.zmin, fill=False, color=colour,
                               lw=2.0 if loc.name in highlight else 1.0))
        x, half = (r.xmin + r.xmax) / 2, 1.6 * len(loc.name)      # about 3.2 blocks a character at fontsize 7
        above = not any(abs(x - px) < half + ph and abs(r.zmin - 1 - pz) < 6 for px, pz, ph in placed)
        z = r.zmin - 1 if above else r.zmax + 1
        placed.append((x, z, half))
        ax.text(x, z, loc.name, ha="center", va="bottom" if above else "top", fontsize=7, color=colour,
                bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.7))
    for m in exit_markers():
        ax.add_patch(Circle((m.x, m.z), m.tolerance, fill=False, ec="#ff00aa", lw=1.2))
    ax.plot([], [], "o", mfc="none", mec="#ff00aa", label="exit marker (a mission ends there)")
    ax.plot([], [], "s", mfc="none", mec="tab:blue", ms=8, label=f"location on the {map_name} map")
    ax.plot([], [], "s", mfc="none", mec="tab:gray", ms=8, label="location not on this map")
    ax.set_xlabel("x (east)")
    ax.set_ylabel("z (south)")
    ax.set_title(title)
    return fig, ax


def save(fig: Any, ax: Any, out: Path) -> None:
    import matplotlib.pyplot as plt

    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=7)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)


def plot_path(world: World, path: Sequence[Point], waypoints: Sequence[Point], out: Path, *,
              title: str = "", map_name: str | None = None) -> None:
    """``map_name``: whose locations are drawn as on the map (default: the most complex built-in)."""
    fig, ax = town_axes(world, map_name or MAPS.builtins()[-1], title)
    if waypoints:
        wx, wz = zip(*waypoints)
        ax.plot(wx, wz, "o--", color="tab:orange", ms=3, lw=0.8, label="A* waypoints")
    if path:
        px, pz = zip(*path)
        ax.plot(px, pz, "-", color="tab:red", lw=1.2, label="observed path")
        ax.plot(px[0], pz[0], "g^", ms=8, label="start")
        ax.plot(px[-1], pz[-1], "rs", ms=6, label="end")
    save(fig, ax, out)
