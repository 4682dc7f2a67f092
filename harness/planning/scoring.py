"""Plan scores: the paper's equations (1)-(2), or the formula the authors' code used.

- ``paper``: S = 1 - P_L * P_A, with P_L = W_L * n_loc / n_total (n_total: the map's locations)
  and P_A = W_A * n_level / n_max. Levels are counted from 1 (the most concrete level is level 1
  of n_max = 3, as the authors' planner prints "level 1 of 3"), so that the location penalty still
  ranks the plans of the most concrete level; counted from 0 every level-0 plan would score 1.
- ``authors``: S = (1 - n_make/4) (1 - n_loc/18) (1 - m/3), rounded to 3 decimals, S = 1 when no
  location must be visited; m is the level's hop count (direct retrieval) or distance threshold
  (similarity, clustering, and none, whose levels the authors ran with thresholds), n_make the
  recipe depth unless the make penalty is off (their runs: 0 at every depth).

A higher score is better. Pure arithmetic.
"""

from __future__ import annotations

from dataclasses import dataclass

AUTHORS_LOCATIONS = 18      # the authors divided by 18 on every map
AUTHORS_MAKE_DEPTHS = 4
AUTHORS_LEVEL_SCALE = 3


@dataclass(frozen=True)
class ScoreRule:
    scoring: str                  # paper | authors
    n_total: int                  # locations on the map
    n_levels: int                 # construal levels of the method
    location_weight: float = 1.0
    abstraction_weight: float = 1.0
    make_penalty: bool = True

    def __call__(self, n_loc: int, depth: int, level: int, level_value: float) -> float:
        if n_loc == 0:
            return 1.0
        if self.scoring == "paper":
            p_l = self.location_weight * n_loc / self.n_total
            p_a = self.abstraction_weight * (level + 1) / self.n_levels
            return 1.0 - p_l * p_a
        if self.scoring == "authors":
            make = depth if self.make_penalty else 0
            s = ((1 - make / AUTHORS_MAKE_DEPTHS) * (1 - n_loc / AUTHORS_LOCATIONS)
                 * (1 - level_value / AUTHORS_LEVEL_SCALE))
            return round(s, 3)
        raise ValueError(f"scoring {self.scoring!r} is not one of paper, authors")
