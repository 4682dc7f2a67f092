"""CLT harness: reproduces and extends "Construal Level Theory for Agent-based Planning".

The package is split by concept (README.md, "Layout"): ``knowledge`` and ``construal`` (where
items are believed to be), ``planning``, ``agent`` (the body in the game), ``malmo`` (the only
socket code on the agent side), ``experiment`` and ``report``. The static game both sides share
(items, town, maze, the project's data, the mission terms) is the package ``clt_world``; the
missions are written by ``mission_xml``; ``mock_minecraft`` is the game server it can run on.
Seams run one way: ``harness`` imports those three, none of them imports ``harness``.
"""

from pathlib import Path

__version__ = "0.1.0"

#: Where this package's source sits: in a source checkout, the checkout (its tests and benchmarks
#: find ``configs/`` there). The package's own files are found as package data (``clt_world.paths``,
#: ``harness.places``), so an installed ``clt`` never reads this.
PROJECT_ROOT = Path(__file__).resolve().parent.parent
