"""Time to write the report of a paper-sized grid (1,200 trials), alone and beside the paper.

    python benchmarks/report.py [--conditions N]

Builds a results store of 1,200 made-up trials per condition (10 tasks x 3 maps x 4
construals x 10 seeds, outcomes and distances drawn with a fixed seed) in a temporary
directory, then times ``build_report`` without and with ``--compare-paper``.
"""

from __future__ import annotations

import argparse
import random
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from harness.report.build import build_report  # noqa: E402
from harness.report.paper import paper_results  # noqa: E402
from results_store import trial_row, write_store  # noqa: E402


def paper_grid(condition: str, config_hash: str, rng: random.Random) -> list[dict]:
    rows = []
    for task in paper_results().task_order:
        for construal in ("none", "direct", "similarity", "clustering"):
            for map_name in ("low", "medium", "high"):
                for seed in range(10):
                    rows.append(trial_row(task, construal, map_name, seed, rng.random() < 0.68,
                                          distance_cm=rng.randint(10_000, 600_000),
                                          plan_time_s=rng.uniform(0, 300), condition=condition,
                                          config_hash=config_hash))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--conditions", type=int, default=1, help="conditions (stores) side by side")
    args = parser.parse_args()
    rng = random.Random(0)
    with tempfile.TemporaryDirectory() as tmp:
        dirs = []
        for k in range(args.conditions):
            d = Path(tmp) / f"results{k}"
            write_store(d, paper_grid(f"c{k}", f"{k:x}" * 64, rng))
            dirs.append(d)
        for compare in (False, True):
            t0 = time.perf_counter()
            build_report(dirs, Path(tmp) / f"report-{compare}", compare_paper=compare)
            seconds = time.perf_counter() - t0
            print(f"report of {1200 * args.conditions} trials in {args.conditions} condition(s)"
                  f"{' with --compare-paper' if compare else ''}: {seconds:.2f} s")


if __name__ == "__main__":
    main()
