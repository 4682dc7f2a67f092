"""The cheap RewardFor* handlers: reaching a position, touching a block type, sending a command,
and the mission's end. Values are Java floats summed as a double, as Malmo's
``MultidimensionalReward`` does (all dimensions are summed into the one reward MalmoEnv sends).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from mock_minecraft.jsonfmt import to_float32
from mock_minecraft.mission import AgentSpec, Handler
from mock_minecraft.quits import block_names, distance_to

if TYPE_CHECKING:
    from mock_minecraft.simulation import Mission


class RewardProducer:
    def per_tick(self, m: "Mission") -> float:
        return 0.0

    def per_command(self) -> float:
        return 0.0

    def at_end(self, description: str) -> float:
        return 0.0


class ReachingPosition(RewardProducer):
    def __init__(self, spec: Handler):
        self.markers = [[h.number("x"), h.number("y"), h.number("z"), to_float32(h.number("tolerance")),
                         to_float32(h.number("reward")), h.flag("oneshot", True)] for h in spec.all("Marker")]

    def per_tick(self, m: "Mission") -> float:
        total = 0.0
        for marker in list(self.markers):
            x, y, z, tolerance, reward, oneshot = marker
            if distance_to(m.player, x, y, z) <= tolerance:
                total += reward
                if oneshot:
                    self.markers.remove(marker)
        return total


class TouchingBlockType(RewardProducer):
    def __init__(self, spec: Handler):
        self.matchers = [{"names": block_names(b), "reward": to_float32(b.number("reward")),
                          "behaviour": b.attrs.get("behaviour", "oncePerBlock"),
                          "cooldown_ticks": b.number("cooldownInMs", 1000.0) / 50.0,
                          "fired": False, "fired_at": set(), "last_tick": None} for b in spec.all("Block")]

    def per_tick(self, m: "Mission") -> float:
        total = 0.0
        for x, y, z, state in m.touching():
            for rule in self.matchers:
                if state.name in rule["names"] and self._applies(rule, (x, y, z), m.tick):
                    rule["fired"] = True
                    rule["last_tick"] = m.tick
                    rule["fired_at"].add((x, y, z))
                    total += rule["reward"]
        return total

    @staticmethod
    def _applies(rule: dict, position: tuple[int, int, int], tick: int) -> bool:
        behaviour = rule["behaviour"]
        if behaviour == "onceOnly":
            return not rule["fired"]
        if behaviour == "oncePerBlock":
            return position not in rule["fired_at"]
        if behaviour == "oncePerTimeSpan":
            return rule["last_tick"] is None or tick - rule["last_tick"] > rule["cooldown_ticks"]
        return True


class SendingCommand(RewardProducer):
    def __init__(self, spec: Handler):
        self.reward = to_float32(spec.number("reward", -1.0))

    def per_command(self) -> float:
        return self.reward


class MissionEnd(RewardProducer):
    def __init__(self, spec: Handler):
        self.cases = {h.attrs.get("description", ""): to_float32(h.number("reward")) for h in spec.all("Reward")}

    def at_end(self, description: str) -> float:
        return self.cases.get(description, 0.0)


REWARDS = {
    "RewardForReachingPosition": ReachingPosition,
    "RewardForTouchingBlockType": TouchingBlockType,
    "RewardForSendingCommand": SendingCommand,
    "RewardForMissionEnd": MissionEnd,
}


def build_rewards(agent: AgentSpec) -> list[RewardProducer]:
    return [REWARDS[h.tag](h) for h in agent.handlers if h.tag in REWARDS]
