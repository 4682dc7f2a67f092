"""The paper's five cosine distances, as the chosen vector source gives them.

    python benchmarks/paper_distances.py [--numberbatch PATH]

Without a path the GloVe 6B 50d stand-in is used; with numberbatch-en-19.08.txt.gz (or
mini.h5) the distances should come out as the paper quotes them (to 3 decimals).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from harness.commands.errors import OneLineParser, add_log_level, run_main
from harness.knowledge.distances import compute
from harness.knowledge.vectors import load_glove, load_mini_h5, load_numberbatch_text

#: The pairs and distances quoted in the paper (section 3 and 3.2), Numberbatch 19.08.
PAPER = {("door", "gate"): 0.422, ("door", "stairs"): 0.734, ("butter", "cake"): 0.648,
         ("bread", "cake"): 0.550, ("butter", "bread"): 0.498}


def main(argv: list[str] | None = None) -> int:
    parser = OneLineParser(prog="paper_distances.py", description=__doc__.splitlines()[0])
    parser.add_argument("--numberbatch", type=Path, help="numberbatch-en-19.08.txt.gz or mini.h5")
    add_log_level(parser, "WARNING")
    return run_main("paper_distances", parser, argv, report)


def report(args: argparse.Namespace) -> int:
    words = sorted({w for pair in PAPER for w in pair})
    if args.numberbatch is None:
        source = load_glove()
    elif args.numberbatch.suffix == ".h5":
        source = load_mini_h5(args.numberbatch, set(words))
    else:
        source = load_numberbatch_text(args.numberbatch, set(words))
    concepts = ["/c/en/" + w for w in words]
    cv = compute(source, concepts)
    index = {w: i for i, w in enumerate(words)}
    print(f"source: {source.label}")
    print(f"  {'pair':<16} {'paper':>7} {'here':>7} {'diff':>7}")
    for (a, b), paper in PAPER.items():
        here = float(cv.distances[index[a], index[b]])
        print(f"  {a + '-' + b:<16} {paper:7.3f} {here:7.3f} {here - paper:+7.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
