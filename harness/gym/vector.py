"""Several envs at once, each in its own process with its own MalmoEnv service:
``gymnasium.vector.AsyncVectorEnv`` over N mock servers (each env starts its own), or over N
running clients (one ``host:port`` each).
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import partial
from typing import Any

import gymnasium as gym
from gymnasium.vector import AsyncVectorEnv

from harness.gym.service import Backend


def _make(env_id: str, kwargs: dict[str, Any]) -> gym.Env:
    """Runs in the worker (importing this module there registers the ids)."""
    return gym.make(env_id, **kwargs)


def vector_env(env_id: str, num_envs: int, *, backends: Sequence[Backend] | None = None,
               context: str | None = None, **kwargs: Any) -> AsyncVectorEnv:
    """``num_envs`` copies of a registered env; ``backends`` gives each its own (default: each
    starts a mock); other keyword arguments go to every ``gymnasium.make``."""
    if num_envs < 1:
        raise ValueError(f"num_envs: {num_envs} should be at least 1")
    if backends is not None and len(backends) != num_envs:
        raise ValueError(f"backends: {len(backends)} given for {num_envs} envs (one each)")
    each = [dict(kwargs, backend=b) for b in backends] if backends is not None else [dict(kwargs)] * num_envs
    return AsyncVectorEnv([partial(_make, env_id, k) for k in each], context=context)
