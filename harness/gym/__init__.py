"""A Gymnasium environment over MalmoEnv: any Malmo mission, on the mock or on a real client.

``MissionEnv(mission, backend=...)`` is a ``gymnasium.Env`` over the harness's MalmoEnv client
(:mod:`harness.malmo.client`); its spaces come from the mission's handlers. Importing this package
registers Malmo's example missions and the CLT town (:mod:`harness.gym.registry`), so
``gymnasium.make("CLT-Town-v0")`` works; :func:`vector_env` runs several in parallel. Needs the
``gym`` extra (``pip install 'clt-harness[gym]'``).
"""

try:
    import gymnasium  # noqa: F401
except ImportError as exc:  # pragma: no cover - only without the extra
    raise ImportError("harness.gym needs Gymnasium: pip install 'clt-harness[gym]'") from exc

from harness.gym.env import EpisodeOver, MissionEnv
from harness.gym.registry import register_envs
from harness.gym.sources import MissionDocument, MissionSource, MissionText
from harness.gym.town import TownTask, town_env
from harness.gym.vector import vector_env

register_envs()

__all__ = ["MissionEnv", "EpisodeOver", "MissionSource", "MissionText", "MissionDocument", "TownTask", "town_env",
           "vector_env", "register_envs"]
