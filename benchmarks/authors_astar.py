"""Route lengths of our A* and the authors' (their makePath) between every ordered pair of a map's
location entrances (or, with --search-points, of all its search points).

    python benchmarks/authors_astar.py [--search-points] [--data DIR]

A route's length is measured on the maze, cell centre to cell centre (4.72 blocks a step east or
west, 4.2 north or south), each finder from its own start and goal cells. Routes on which their
search gave up short of the goal are counted apart and left out of the comparison.
"""

from __future__ import annotations

import argparse
import os
import statistics

from clt_world import MAP_SETS, load_world
from clt_world.authors_astar import AuthorsPathFinder
from clt_world.maze import Cell, Maze
from harness.config import Config


def length(maze: Maze, cells: list[Cell]) -> float:
    dx, dz = maze.cell_size
    return sum(dz if a[0] != b[0] else dx for a, b in zip(cells, cells[1:]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--search-points", action="store_true", help="every search point, not only entrances")
    ap.add_argument("--data", default=os.environ.get("CLT_DATA") or str(Config().clt_dir))
    args = ap.parse_args()

    world = load_world(args.data)
    maze, ours, theirs = world.maze, world.paths, AuthorsPathFinder(world.maze)
    what = "search points" if args.search_points else "entrances"
    print(f"route length in blocks (cell centre to centre), ours vs the authors', every ordered pair of {what}")
    print(f"{'map':<7} {'pairs':>6} {'ours mean':>9} {'median':>7} {'theirs mean':>11} {'median':>7} "
          f"{'longer':>7} {'equal':>6} {'shorter':>7} {'max +':>7} {'gave up':>7}")
    for map_name in MAP_SETS:
        locations = world.town.locations(map_name)
        points = [p for loc in locations for _, p in (loc.search_points() if args.search_points
                                                      else (("entrance", loc.entrance),))]
        pairs = [(a, b) for a in points for b in points if a != b]
        mine, their, gave_up = [], [], 0
        for a, b in pairs:
            cells = theirs.cell_path(theirs.node_of(round(a[0]), round(a[1])), theirs.node_of(*b))
            if not theirs.reaches(a, b):
                gave_up += 1
                continue
            mine.append(length(maze, ours.cell_path(maze.nearest_free(*a), maze.nearest_free(*b))))
            their.append(length(maze, cells))
        n = len(mine)
        diffs = [t - m for m, t in zip(mine, their)]
        longer = sum(d > 1e-6 for d in diffs)
        shorter = sum(d < -1e-6 for d in diffs)
        print(f"{map_name:<7} {len(pairs):>6} {statistics.mean(mine):>9.1f} {statistics.median(mine):>7.1f} "
              f"{statistics.mean(their):>11.1f} {statistics.median(their):>7.1f} {100 * longer / n:>6.1f}% "
              f"{100 * (n - longer - shorter) / n:>5.1f}% {100 * shorter / n:>6.1f}% {max(diffs):>7.1f} {gave_up:>7}")


if __name__ == "__main__":
    main()
