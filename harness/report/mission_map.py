"""A top-down picture of one mission as its XML draws it, with the map's locations labelled.

The picture is made from the generated document itself (ground layer, every DrawCuboid in
order, every DrawBlock and DrawItem, the Placement and the exit markers), so it shows what
Malmo will build, not what the builder meant to write; with a census
(:mod:`harness.experiment.census`, run on a mock unless ``--no-census``) it marks the items the
world hides on blocks or removes, and where pushed items end:

    clt map --map high [--seed 0] [--config C] [--xml FILE] [--no-census] [-o PNG]
    python -m harness.commands.map ...   (the same)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from lxml import etree

from clt_world import Location, Rect
from clt_world.mission_terms import FLOOR_Y, MALMO_NS
from harness.experiment.census import Census

NS = {"m": MALMO_NS}
TOP_Y = 15  # the picture looks down from here

#: Colours of the built town's scenery (clt_world/data/town_palette.yaml); other types get a cycle.
SCENERY_COLOURS = {
    "double_stone_slab": "#c8c8c8", "double_stone_slab:cobblestone": "#8a8a8a",
    "double_stone_slab:stone_brick": "#a9a49b", "double_stone_slab2": "#a8432a",
    "purpur_double_slab": "#b48bc4", "double_wooden_slab:oak": "#c8a86b", "double_wooden_slab:spruce": "#7a5a34",
    "double_wooden_slab:birch": "#e6d9a0", "double_wooden_slab:jungle": "#b8865a",
    "double_wooden_slab:acacia": "#d2794a", "double_wooden_slab:dark_oak": "#4e3620",
}


@dataclass
class TopView:
    """What the mission draws, seen from above: per block column the top block's key."""
    x0: int
    z0: int
    top: np.ndarray                 # int codes [z, x]; 0 = nothing drawn (or air)
    keys: list[str]                 # code -> "type" or "type:variant"; keys[0] = "air"
    items: list[tuple[int, int]] = field(default_factory=list)    # DrawItem columns
    blocks: list[tuple[int, int]] = field(default_factory=list)   # DrawBlock columns
    start: tuple[float, float] | None = None
    exits: list[tuple[float, float, float]] = field(default_factory=list)  # x, z, tolerance


def top_view(xml: str | bytes, extent: Rect) -> TopView:
    root = etree.fromstring(xml.encode("utf-8") if isinstance(xml, str) else xml)
    x0, z0 = int(extent.xmin), int(extent.zmin)
    nx, nz = int(extent.xmax) - x0, int(extent.zmax) - z0
    voxels = np.zeros((TOP_Y - FLOOR_Y + 1, nz, nx), dtype=np.int16)
    keys = ["air"]

    def code(key: str) -> int:
        if key not in keys:
            keys.append(key)
        return keys.index(key)

    flat = root.find(".//m:FlatWorldGenerator", NS)
    layers = (flat.get("generatorString") or "").split(";") if flat is not None else []
    if len(layers) > 1 and layers[1]:  # "version;layers;biome;features": the top layer shows
        voxels[0] = code(layers[1].split(",")[-1].split("*")[-1].removeprefix("minecraft:"))
    for el in root.iterfind(".//m:DrawingDecorator/m:DrawCuboid", NS):
        a = {k: int(el.get(k)) for k in ("x1", "y1", "z1", "x2", "y2", "z2")}
        key = el.get("type") + (f":{el.get('variant')}" if el.get("variant") else "")
        ys = slice(max(min(a["y1"], a["y2"]), FLOOR_Y) - FLOOR_Y, min(max(a["y1"], a["y2"]), TOP_Y) - FLOOR_Y + 1)
        zs = slice(max(min(a["z1"], a["z2"]) - z0, 0), max(min(max(a["z1"], a["z2"]) - z0 + 1, nz), 0))
        xs = slice(max(min(a["x1"], a["x2"]) - x0, 0), max(min(max(a["x1"], a["x2"]) - x0 + 1, nx), 0))
        voxels[ys, zs, xs] = 0 if key == "air" else code(key)
    filled = voxels > 0
    highest = np.where(filled.any(axis=0), filled.shape[0] - 1 - np.argmax(filled[::-1], axis=0), 0)
    top = np.take_along_axis(voxels, highest[None], axis=0)[0]
    view = TopView(x0, z0, top, keys)
    for el in root.iterfind(".//m:DrawingDecorator/*", NS):
        name = etree.QName(el).localname
        if name in ("DrawItem", "DrawBlock"):
            (view.items if name == "DrawItem" else view.blocks).append((int(el.get("x")), int(el.get("z"))))
    placement = root.find(".//m:AgentStart/m:Placement", NS)
    if placement is not None:
        view.start = (float(placement.get("x")), float(placement.get("z")))
    view.exits = [(float(m.get("x")), float(m.get("z")), float(m.get("tolerance", 0.5)))
                  for m in root.iterfind(".//m:AgentQuitFromReachingPosition/m:Marker", NS)]
    return view


def render(view: TopView, locations: tuple[Location, ...], out: Path, title: str,
           census: Census | None = None) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap, to_rgba
    from matplotlib.patches import Circle, Patch, Rectangle

    cycle = plt.get_cmap("tab20").colors
    colours = ["#ffffff"] + [SCENERY_COLOURS.get(k, cycle[i % len(cycle)]) for i, k in enumerate(view.keys[1:])]
    nz, nx = view.top.shape
    fig, ax = plt.subplots(figsize=(14, 12.5), dpi=110)
    ax.imshow(view.top, cmap=ListedColormap([to_rgba(c) for c in colours]), vmin=0, vmax=len(colours) - 1,
              interpolation="nearest", extent=(view.x0, view.x0 + nx, view.z0 + nz, view.z0))
    if view.items:
        xs, zs = np.array(view.items).T + 0.5
        ax.scatter(xs, zs, s=3, c="#1f3cff", marker="o", linewidths=0, label=f"DrawItem ({len(view.items)})")
    if view.blocks:
        xs, zs = np.array(view.blocks).T + 0.5
        ax.scatter(xs, zs, s=4, c="#111111", marker="s", linewidths=0, label=f"DrawBlock ({len(view.blocks)})")
    if census is not None:
        _mark_fates(ax, census)
    labels: list[tuple[float, float, float]] = []  # (x centre, z, half width) of labels placed so far
    for loc in locations:
        r = loc.rect
        ax.add_patch(Rectangle((r.xmin, r.zmin), r.xmax - r.xmin + 1, r.zmax - r.zmin + 1, fill=False, lw=0.8,
                               ec="black", ls="--"))
        x, half = (r.xmin + r.xmax + 1) / 2, 1.3 * len(loc.name)  # about 2.6 blocks per character
        above = not any(abs(x - lx) < half + lh and abs(r.zmin - 1 - lz) < 5 for lx, lz, lh in labels)
        z = r.zmin - 1 if above else r.zmax + 2
        labels.append((x, z, half))
        ax.text(x, z, loc.name, ha="center", va="bottom" if above else "top", fontsize=9, weight="bold",
                bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
        ax.plot(*loc.entrance, marker="v", ms=6, c="#00a000")
    for x, z, tol in view.exits:
        ax.add_patch(Circle((x, z), tol, fill=False, ec="#ff00aa", lw=1.5))
    if view.start:
        ax.plot(*view.start, marker="*", ms=16, c="gold", mec="black", label="agent start")
    ax.plot([], [], "v", c="#00a000", label="entrance (map.xlsx)")
    ax.plot([], [], "o", mfc="none", mec="#ff00aa", label="exit marker (tolerance)")
    handles, _ = ax.get_legend_handles_labels()
    handles += [Patch(fc=colours[i], ec="grey", label=k) for i, k in enumerate(view.keys) if i]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=8, title="top block / draws")
    ax.set_xlabel("x (east)")
    ax.set_ylabel("z (south)")
    ax.set_title(title)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    plt.close(fig)
    return out


#: How the census's fates are marked: (marker, face colour, edge colour, size, label).
FATE_MARKS = {"hidden": ("x", "#e00000", None, 18, "item hidden on a block"),
              "removed": ("X", "#000000", None, 22, "item removed by a later draw"),
              "moved": ("o", "#ffffff", "#000000", 14, "item pushed out of a block, where it ended")}


def _mark_fates(ax, census: Census) -> None:
    for fate, (marker, face, edge, size, label) in FATE_MARKS.items():
        ended = [d for d in census.items if d.fate == fate]
        if not ended:
            continue
        points = [(d.at[0], d.at[2]) if fate == "moved" and d.at else (d.x + 0.5, d.z + 0.5) for d in ended]
        xs, zs = np.array(points).T
        ax.scatter(xs, zs, s=size, c=face, edgecolors=edge, marker=marker, linewidths=0.8,
                   label=f"{label} ({len(ended)})")
