"""Time to compute one construal level for all 746 items x 18 locations (the high map).

    python benchmarks/construal.py [--numberbatch PATH] [--repeat N] [--data DIR]

For each vector source (GloVe 6B 50d always; Numberbatch when a path is given), each method
and each level, prints the median time of one ``construe`` call, on the initial beliefs
(ConceptNet's hop-0 answers), after every item has been seen at its survey location, and on
dense beliefs (every location of hops 0-2, far more than an agent holds), with the
paper's defaults and with the authors' quirks. Knowledge building (vectors, distances) is
done once beforehand and not timed: it is cached on disk.
"""

from __future__ import annotations

import argparse
import logging
import os
import statistics
import tempfile
import time
from pathlib import Path

from clt_world import load_world
from harness.config import Config, with_overrides
from harness.construal import CONSTRUAL_METHODS, ConstrualParams, Facts, construe, initial_beliefs, revise
from harness.construal.direct import level_table
from harness.knowledge.build import build_knowledge


def median_ms(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1e3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--numberbatch", type=Path, help="numberbatch-en-19.08.txt.gz or mini.h5")
    ap.add_argument("--repeat", type=int, default=30)
    ap.add_argument("--data", default=os.environ.get("CLT_DATA") or str(Config().clt_dir))
    args = ap.parse_args()
    logging.basicConfig(level=logging.ERROR)

    world = load_world(args.data)
    cache = Path(tempfile.gettempdir()) / "clt-bench-vectors"
    sources = {"glove": None}
    if args.numberbatch:
        sources["numberbatch"] = args.numberbatch
    for kind, path in sources.items():
        cfg = with_overrides(Config(), data={"clt_dir": args.data},
                             knowledge={"vectors": kind, "vectors_path": path, "vectors_cache": cache})
        knowledge = build_knowledge(world, "high", cfg)
        initial = initial_beliefs(knowledge)
        seen = revise(initial, Facts(frozenset((it.name, it.survey[2]) for it in world.items.items_in_order)))
        dense = level_table(knowledge, 2, cumulative=True)
        print(f"\n{knowledge.vector_source}: {len(knowledge.items)} items x {len(knowledge.locations)} locations, "
              f"{len(knowledge.missing_vectors)} without a vector; beliefs: initial {int(initial.matrix.sum())} "
              f"pairs, all seen {int(seen.matrix.sum())}, dense {int(dense.matrix.sum())}; "
              f"median of {args.repeat} runs, ms per level")
        print(f"  {'method':<11} {'params':<8} {'beliefs':<9} " + " ".join(f"{'level ' + str(l):>8}" for l in range(3)))
        for method in CONSTRUAL_METHODS.names():
            for label, params in (("paper", ConstrualParams()), ("authors", ConstrualParams.authors())):
                for name, beliefs in (("initial", initial), ("all seen", seen), ("dense", dense)):
                    cells = [median_ms(lambda: construe(method, beliefs, Facts(), level, knowledge, params),
                                       args.repeat) for level in range(3)]
                    print(f"  {method:<11} {label:<8} {name:<9} " + " ".join(f"{c:8.2f}" for c in cells))


if __name__ == "__main__":
    main()
