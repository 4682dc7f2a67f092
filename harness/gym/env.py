"""A Gymnasium environment over one Malmo mission, through the harness's MalmoEnv client.

Each ``reset`` starts the mission afresh (quitting a running one) and each ``step`` is one
MalmoEnv Step: the action's commands go out, the observation JSON and frame that come back are
the observation, the Step's reward is the reward (the sum of the mission's RewardFor* producers
since the last Step, as Malmo adds them up), and the mission's end is read as terminated or
truncated (:mod:`harness.gym.endings`). Spaces come from the mission's handlers
(:mod:`harness.gym.actions`, :mod:`harness.gym.observations`).

On the stepped mock (the default backend) an episode is a function of the mission, the seed and
the actions. On a real client (or the mock's free clock) the world runs in real time: a Step
returns what has happened since the last one.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from harness.gym.actions import ActionMapping
from harness.gym.endings import DEFAULT_MARGIN, Ending, MissionClock, ending
from harness.gym.frame_tap import FrameTap
from harness.gym.handlers import read_handlers
from harness.gym.observations import ObservationMapping
from harness.gym.service import Backend, Service
from harness.gym.sources import MissionSource, mission_source
from harness.malmo.observation import Observation
from harness.malmo.record import Recorder

log = logging.getLogger(__name__)


class EpisodeOver(RuntimeError):
    """``step`` after the episode ended (call ``reset``)."""


class MissionEnv(gym.Env):
    """One Malmo mission as a ``gymnasium.Env``.

    - ``mission``: a mission file's path, a mission XML string, or a
      :class:`~harness.gym.sources.MissionSource` (e.g. :class:`harness.gym.town.TownTask`);
    - ``backend``: ``"mock"`` (a mock server this env starts and stops), ``"host:port"``, a
      ``BackendConfig`` or a mapping of its keys (:mod:`harness.gym.service`);
    - ``actions``: a list of commands to use as a ``Discrete`` action space instead of the
      mission's mapping; ``commands``: the command handlers the mapped space covers (default all);
    - ``max_entities``: rows per NearbyEntities range;
    - ``time_up_margin_ticks``: see :mod:`harness.gym.endings` (default: the ticks of a Step plus
      the mock's lag on a stepped mock, 5 elsewhere);
    - ``recorder``: a :class:`~harness.malmo.record.Recorder` that records every mission's traffic
      (for ``clt show`` and ``clt replay``).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(self, mission: MissionSource | str | os.PathLike[str], *, backend: Backend = "mock",
                 render_mode: str | None = None, actions: Sequence[str] | None = None,
                 commands: Sequence[str] | None = None, max_entities: int = 16,
                 time_up_margin_ticks: int | None = None, recorder: Recorder | None = None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: {render_mode!r} is not one of {self.metadata['render_modes']}")
        self.render_mode = render_mode
        self.source = mission_source(mission)
        self.handlers = read_handlers(self.source.document(None).xml)
        self.actions = ActionMapping(self.handlers, actions=actions, commands=commands)
        self.observations = ObservationMapping(self.handlers, max_entities)
        self.action_space = self.actions.space
        self.observation_space = self.observations.space
        self.service = Service(backend)
        if time_up_margin_ticks is None:
            stepped = self.service.stepped
            cfg = self.service.config
            time_up_margin_ticks = cfg.ticks_per_step + cfg.lag_ticks if stepped else DEFAULT_MARGIN
        self.time_up_margin_ticks = time_up_margin_ticks
        self.metadata = {**self.metadata, "render_fps": round(1000 / self.handlers.ms_per_tick)}
        #: The harness's parse of the newest observation JSON (every key the mission sent).
        self.last_observation = Observation()
        #: How the last episode ended (None while it runs).
        self.last_ending: Ending | None = None
        self._tap = FrameTap(recorder)
        self._clock: MissionClock | None = None
        self._obs: dict[str, np.ndarray] = {}
        self._ended_at_reset = False
        self._quit_sent = False        # the agent has sent quit this episode (a real client ends a tick or more later)

    # -- the Gymnasium API -------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        super().reset(seed=seed)
        document = self.source.document(seed, self.np_random)
        client = self.service.client()
        client.recorder = self._tap
        first = client.start_mission(document.xml)
        self.actions.reset()
        self.observations.reset()
        self.last_observation = first
        self.last_ending = None
        self._quit_sent = False
        self._clock = MissionClock(self.handlers, first, self.service.ticks_per_step)
        self._obs = self.observations.convert(first, self._tap.frame, fresh=True)
        self._ended_at_reset = client.done
        if client.done:
            self.last_ending = ending(self.handlers, self._clock, first, quit_sent=False,
                                      margin=self.time_up_margin_ticks)
        info = {"mission": self.source.name, "seeded": list(document.seeded), "address": client.address}
        return self._obs, info

    def step(self, action: Any) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        if self._clock is None:
            raise EpisodeOver("step before reset: call reset() first")
        if self.last_ending is not None and self._ended_at_reset:
            self._ended_at_reset = False           # the mission ended on its first tick: say so once
            return (self._obs, 0.0, self.last_ending.terminated, self.last_ending.truncated,
                    {"fresh": False, "commands": [], "ending": self.last_ending.reason})
        if self.last_ending is not None:
            raise EpisodeOver(f"the episode has ended ({self.last_ending.reason}): call reset()")
        lines = self.actions.commands(action)
        self._quit_sent = self._quit_sent or self.actions.quits(lines)
        result = self.service.client().step(lines)
        self.last_observation = result.observation
        self._clock.step(result.observation)
        self._obs = self.observations.convert(result.observation, self._tap.frame if self._tap.fresh else b"",
                                              fresh=result.fresh)
        terminated = truncated = False
        info: dict[str, Any] = {"fresh": result.fresh, "commands": lines}
        if result.done:
            self.last_ending = ending(self.handlers, self._clock, result.observation,
                                      quit_sent=self._quit_sent, margin=self.time_up_margin_ticks)
            terminated, truncated = self.last_ending.terminated, self.last_ending.truncated
            info["ending"] = self.last_ending.reason
        return self._obs, float(result.reward), terminated, truncated, info

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        pov = self._obs.get("pov")
        if pov is None:
            height, width, _channels = self.handlers.video
            return np.zeros((height, width, 3), np.uint8)
        return pov[..., :3].copy()

    def close(self) -> None:
        self._clock = None
        self.service.close()
        super().close()
