"""The registered ids: Malmo's example missions and the CLT town with a task.

``import harness.gym`` registers them (or name the module in the id:
``gymnasium.make("harness.gym:CLT-Town-v0")``). Malmo's examples are read from
``MALMO_MISSIONS_PATH`` (by default ``../shared/malmo/missions`` beside this checkout) when the env
is made. Keyword arguments of ``gymnasium.make`` go to :class:`~harness.gym.env.MissionEnv`
(``backend=``, ``actions=``...) or, for the town, to :func:`~harness.gym.town.town_env`
(``task=``, ``map_name=``, ``config=``...).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import gymnasium as gym

from clt_world.paths import beside_checkout

#: id -> the example mission's file name in MALMO_MISSIONS_PATH
MALMO_EXAMPLES = {
    "Malmo-CliffWalking-v0": "cliffwalking.xml",
    "Malmo-DefaultFlatWorld-v0": "defaultflatworld.xml",
}
TOWN_IDS = {
    "CLT-Town-v0": {"task": "cake", "map_name": "low", "commands": ["ContinuousMovementCommands"]},
}


def malmo_missions_dir() -> Path:
    """Malmo's example missions: ``MALMO_MISSIONS_PATH``, else (in a source checkout) ``../shared/malmo/missions``."""
    env = os.environ.get("MALMO_MISSIONS_PATH")
    found = Path(env).expanduser() if env else beside_checkout("malmo", "missions")
    if found is None:
        raise FileNotFoundError("Malmo's example missions: set MALMO_MISSIONS_PATH to the folder that holds them")
    return found


def malmo_example(file_name: str, **env_kwargs: Any):
    """A :class:`~harness.gym.env.MissionEnv` on one of Malmo's example missions."""
    from harness.gym.env import MissionEnv

    path = malmo_missions_dir() / file_name
    if not path.is_file():
        raise FileNotFoundError(f"{path}: Malmo's example mission is not there; set MALMO_MISSIONS_PATH to the folder "
                                "that holds it")
    return MissionEnv(path, **env_kwargs)


def register_envs() -> None:
    """Register every id (again is harmless)."""
    for env_id, file_name in MALMO_EXAMPLES.items():
        if env_id not in gym.registry:
            gym.register(env_id, entry_point="harness.gym.registry:malmo_example", kwargs={"file_name": file_name})
    for env_id, kwargs in TOWN_IDS.items():
        if env_id not in gym.registry:
            gym.register(env_id, entry_point="harness.gym.town:town_env", kwargs=dict(kwargs))
