"""CLT harness: reproduces and extends "Construal Level Theory for Agent-based Planning".

The package is split by concept (see ``DESIGN.md``): ``world`` (the static game data),
``knowledge`` and ``construal`` (where items are believed to be), ``planning``, ``agent``
(the body in the game), ``malmo`` (the only socket code on the agent side), ``experiment``
and ``report``.
"""

from pathlib import Path

__version__ = "0.1.0"

#: The project checkout (holds ``configs/`` and ``data/``).
PROJECT_ROOT = Path(__file__).resolve().parent.parent
