"""Size and generation time of one plan run's mission XML, per map and world mode.

    python benchmarks/mission_build.py [--runs N] [--data DIR]

Time is per build_mission call, validation against Mission.xsd included, median over N calls:
``new seed`` gives every call another seed (the first mission of a trial: item placement is
computed), ``same seed`` repeats one (a trial's later plan runs: placement is cached).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections import Counter

from lxml import etree

from clt_world import load_world
from harness.config import Config, MissionConfig
from mission_xml import build_mission

MODES = {"built": MissionConfig(), "file": MissionConfig(world="file", world_file="saves/small_town")}


def median_ms(call, args_per_run) -> float:
    times = []
    for args in args_per_run:
        t = time.perf_counter()
        call(*args)
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1e3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--data", default=os.environ.get("CLT_DATA") or str(Config().clt_dir))
    args = ap.parse_args()

    t = time.perf_counter()
    world = load_world(args.data)
    print(f"world data loaded in {(time.perf_counter() - t) * 1e3:.0f} ms (once per process)")
    print(f"{'map':<7} {'world':<6} {'bytes':>7} {'DrawCuboid':>10} {'DrawBlock':>9} {'DrawItem':>8} "
          f"{'new seed ms':>11} {'same seed ms':>12}")
    for mode, cfg in MODES.items():
        for map_name in ("low", "medium", "high"):
            xml = build_mission(world, cfg, map_name=map_name, seed=0)
            root = etree.fromstring(xml.encode())
            draws = root.iter("{*}DrawCuboid", "{*}DrawBlock", "{*}DrawItem")
            counts = Counter(etree.QName(el).localname for el in draws)
            build = lambda seed: build_mission(world, cfg, map_name=map_name, seed=seed)  # noqa: E731
            cold = median_ms(build, [(1000 + i,) for i in range(args.runs)])
            warm = median_ms(build, [(0,)] * args.runs)
            print(f"{map_name:<7} {mode:<6} {len(xml.encode()):>7} {counts['DrawCuboid']:>10} {counts['DrawBlock']:>9} "
                  f"{counts['DrawItem']:>8} {cold:>11.1f} {warm:>12.1f}")


if __name__ == "__main__":
    main()
