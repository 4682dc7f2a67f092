"""The generator's own heights and margins (the terms it shares with the agent are in
:mod:`clt_world.mission_terms`).

A block drawn higher than ``TOP_VISIBLE_Y`` could not be seen by an agent walking the town: from
the ground ``block_obs`` sees y = FLOOR_Y..GROUND_Y + 1.
"""

from __future__ import annotations

from clt_world.mission_terms import BLOCK_OBS_MAX, GROUND_Y

#: The highest y an agent on the ground sees in ``block_obs``.
TOP_VISIBLE_Y = GROUND_Y + BLOCK_OBS_MAX[1]

#: Items are drawn this many blocks in from the edges of their location's rectangle (the authors').
INTERIOR_MARGIN = 3
