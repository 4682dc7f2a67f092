"""harness.gym's environments against real mock_minecraft processes over TCP: Gymnasium's own
checker, random rollouts on every registered id, seeds, the vector env over two mocks, and the
episode's end under the mock's free clock (a real client's timing)."""

from __future__ import annotations

import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import harness.gym
from harness import PROJECT_ROOT
from harness.config import ConfigError
from harness.gym import EpisodeOver, MissionEnv, TownTask, vector_env
from harness.gym.registry import MALMO_EXAMPLES, TOWN_IDS, malmo_missions_dir
from harness.malmo.client import MalmoEnvClient
from harness.malmo.record import Recorder, read_record
from harness.malmo.replay import replay_record
from mock_missions import FLOOR_Y, MissionParts, representative_mission

IDS = [*MALMO_EXAMPLES, *TOWN_IDS]
CLIFF = (malmo_missions_dir() / "cliffwalking.xml").read_text()
GOAL_REWARD = ('<RewardForReachingPosition><Marker x="0.5" y="4" z="4.5" tolerance="1" reward="100"/>'
               '</RewardForReachingPosition>')


def mission(**parts) -> str:
    return representative_mission(MissionParts(**parts))


def rollout(env: gym.Env, seed: int, steps: int) -> list[tuple]:
    """(observation, reward, terminated, truncated) of an episode of seeded random actions."""
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    out = [(obs, 0.0, False, False)]
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        out.append((obs, reward, terminated, truncated))
        if terminated or truncated:
            break
    return out


def same(a: list[tuple], b: list[tuple]) -> bool:
    return len(a) == len(b) and all(
        ra == rb and ta == tb and ua == ub and oa.keys() == ob.keys() and all(np.array_equal(oa[k], ob[k]) for k in oa)
        for (oa, ra, ta, ua), (ob, rb, tb, ub) in zip(a, b))


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasiums_checker_passes_without_a_warning(env_id, mock):
    env = gym.make(env_id, backend=str(mock))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    env.close()
    said = [str(w.message) for w in caught if "WARN" in str(w.message)]
    assert said == []


@pytest.mark.parametrize("env_id", IDS)
def test_a_random_agent_plays_each_registered_id_to_its_end(env_id, mock):
    env = gym.make(env_id, backend=str(mock))
    episode = rollout(env, seed=1, steps=3000)
    obs, _, terminated, truncated = episode[-1]
    assert terminated or truncated
    assert all(o in env.observation_space for o, *_ in episode)
    stats = dict(zip(env.unwrapped.observations.stats_keys, obs["stats"]))
    assert stats["TotalTime"] > 0 and env.unwrapped.last_observation.total_time == stats["TotalTime"]
    ending = env.unwrapped.last_ending
    assert ending.truncated == (ending.reason == "time limit")
    if ending.truncated:                  # the mission ran its whole time: ceil(timeLimitMs / 50) ticks
        assert stats["TotalTime"] == env.unwrapped.handlers.time_limit_ticks
    with pytest.raises(EpisodeOver):
        env.step(env.action_space.sample())
    env.close()


def test_cliff_walking_rewards_come_from_its_reward_producers(mock):
    env = MissionEnv(CLIFF, backend=str(mock))
    west = env.actions.discrete.index("movewest 1")
    env.reset(seed=0)
    _, r1, term1, _, _ = env.step(west)                       # x 4.5 -> 3.5: sandstone floor
    _, r2, term2, trunc2, info = env.step(west)               # x 2.5 ... still floor
    assert (r1, term1, r2, term2) == (0.0, False, 0.0, False)
    for _ in range(3):
        _, reward, terminated, truncated, info = env.step(west)
        if terminated:
            break
    assert (reward, terminated, truncated, info["ending"]) == (-100.0, True, False, "agent quit")   # into the lava
    env.close()


def test_the_same_seed_gives_the_same_trajectory_and_another_seed_another_town(mock):
    for env_id, steps in (("Malmo-CliffWalking-v0", 40), ("CLT-Town-v0", 150)):
        env = gym.make(env_id, backend=str(mock))
        first, again = rollout(env, seed=3, steps=steps), rollout(env, seed=3, steps=steps)
        assert same(first, again), env_id
        env.close()
    town = gym.make("CLT-Town-v0", backend=str(mock))
    start3, _ = town.reset(seed=3)
    start4, _ = town.reset(seed=4)
    assert not np.array_equal(start3["stats"], start4["stats"])      # the trial seed moves the agent's start
    town.close()


def test_the_town_rewards_reaching_the_task_item_and_ends_there(mock):
    source = TownTask("cake", "low")
    place = source.places(0)[0]
    env = MissionEnv(source, backend=str(mock), actions=["", f"tp {place.x + 0.5} 4 {place.z - 1.0}"])
    env.reset(seed=0)
    _, reward, terminated, truncated, info = env.step(1)
    assert (reward, terminated, truncated, info["ending"]) == (100 + 5 + 10 + 20, True, False, "position")
    env.close()


def test_a_town_task_that_is_not_an_item_is_refused_with_the_spelling_meant():
    with pytest.raises(ConfigError, match="did you mean 'cake'"):
        TownTask("Cake ")
    with pytest.raises(ConfigError, match="'huge'"):
        TownTask("cake", "huge")


def test_the_vector_env_steps_two_mocks_at_once():
    envs = vector_env("Malmo-DefaultFlatWorld-v0", 2)
    try:
        obs, infos = envs.reset(seed=0)
        assert len(set(infos["address"])) == 2                  # a mock server each
        forward = np.zeros((2, 8), np.float32)
        forward[0, 0], forward[1, 0] = 1.0, -1.0               # env 0 walks forward, env 1 backward
        for _ in range(40):
            obs, rewards, terminated, truncated, _ = envs.step(forward)
        assert obs["pov"].shape == (2, 240, 320, 3) and not terminated.any() and not truncated.any()
        z = obs["stats"][:, 2]                                  # both start at z 0.5 facing +z
        assert z[0] > 2.0 and z[1] < -1.0
    finally:
        envs.close()


@pytest.mark.parametrize("limit_ms, ticks, per_step", [(1000, 20, 1), (1010, 21, 1), (1000, 20, 5)])
def test_on_the_stepped_mock_a_mission_truncates_after_its_time_limits_ticks(limit_ms, ticks, per_step):
    env = MissionEnv(mission(time_limit_ms=limit_ms), backend={"kind": "mock", "ticks_per_step": per_step},
                     commands=["ContinuousMovementCommands"])
    env.reset(seed=0)                     # its Step runs the first Step's ticks
    steps = -(-ticks // per_step) - 1
    ends = [env.step(np.zeros(8, np.float32))[2:4] for _ in range(steps)]
    assert ends == [(False, False)] * (steps - 1) + [(False, True)]
    assert env.last_observation.total_time == ticks and env.last_ending.reason == "time limit"
    env.close()


FREE = {"kind": "mock", "mock_clock": "free"}


def test_under_real_client_timing_a_mission_truncates_at_its_time_limit():
    env = MissionEnv(mission(ms_per_tick=5, time_limit_ms=1000), backend=FREE, commands=["ContinuousMovementCommands"])
    env.reset(seed=0)
    steps, terminated, truncated = 0, False, False
    while not (terminated or truncated):
        _, _, terminated, truncated, info = env.step(np.zeros(8, np.float32))
        steps += 1
    assert (terminated, truncated, info["ending"]) == (False, True, "time limit")
    assert env.last_observation.total_time == 20                # ceil(1000 / 50) ticks
    env.close()


def test_under_real_client_timing_reaching_a_goal_terminates_with_its_reward():
    xml = mission(ms_per_tick=5, time_limit_ms=20000, markers=[(0.5, FLOOR_Y, 4.5, 1.0)], extra_handlers=GOAL_REWARD)
    env = MissionEnv(xml, backend=FREE, actions=["move 1", "", "quit"])
    env.reset(seed=0)
    total, terminated, truncated = 0.0, False, False
    while not (terminated or truncated):
        _, reward, terminated, truncated, info = env.step(0)
        total += reward
    assert (terminated, truncated, info["ending"], total) == (True, False, "position", 100.0)
    env.reset(seed=0)
    _, _, terminated, truncated, info = env.step(2)
    while not (terminated or truncated):          # a real client ends the mission some ticks after quit
        _, _, terminated, truncated, info = env.step(1)
    assert (terminated, truncated, info["ending"]) == (True, False, "quit")
    env.close()


def test_cliff_walking_under_real_client_timing_falls_into_the_lava():
    env = MissionEnv(CLIFF.replace("<MsPerTick>50</MsPerTick>", "<MsPerTick>5</MsPerTick>"), backend=FREE)
    env.reset(seed=0)
    west = env.actions.discrete.index("movewest 1")
    total, terminated, truncated = 0.0, False, False
    for _ in range(2000):
        _, reward, terminated, truncated, info = env.step(west)
        total += reward
        if terminated or truncated:
            break
    assert (terminated, truncated, info["ending"], total) == (True, False, "agent quit", -100.0)
    env.close()


def test_render_gives_the_frame_and_the_random_agent_example_runs(mock):
    env = gym.make("Malmo-CliffWalking-v0", backend=str(mock), render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (480, 640, 3) and frame.dtype == np.uint8
    env.close()
    run = subprocess.run([sys.executable, str(PROJECT_ROOT / "examples" / "random_agent.py"), "--env", "Malmo-CliffWalking-v0",
                          "--episodes", "2", "--backend", str(mock)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    lines = [line for line in run.stdout.splitlines() if line.startswith("episode")]
    assert len(lines) == 2 and all("return" in line for line in lines)


def test_an_envs_record_replays_on_the_mock_without_divergence(mock, tmp_path):
    path = tmp_path / "episodes.jsonl.gz"
    with Recorder(path, trial="gym episodes") as recorder:
        env = MissionEnv(CLIFF, backend=str(mock), recorder=recorder)
        episodes = [rollout(env, seed, steps=30) for seed in (1, 2)]
        env.close()
    record = read_record(path)
    assert [len(m.steps) for m in record.missions] == [len(e) - 1 for e in episodes]
    host, port = str(mock).rsplit(":", 1)
    with MalmoEnvClient(host, int(port)) as client:
        replays = replay_record(record, client)
    assert [r.divergence for r in replays] == [None, None]


def test_registration_is_the_packages():
    assert all(env_id in gym.registry for env_id in IDS)
    assert harness.gym.MissionEnv is MissionEnv
