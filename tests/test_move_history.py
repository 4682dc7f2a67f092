"""The navigator's stall test: commanded forward for a whole window and hardly moved."""

from harness.agent.navigation import MoveHistory


def fed(moves: list[float], step: float = 0.0) -> MoveHistory:
    """A history of one entry a tick, the walker moving ``step`` blocks along x each tick."""
    h = MoveHistory(window=20, distance=0.35)
    for t, move in enumerate(moves):
        h.add(t, t * step, 0.0, move)
    return h


def test_pushing_forward_without_moving_is_a_stall():
    h = fed([1.0] * 21)
    assert not h.stalled(19)          # not yet a whole window
    assert h.stalled(20)


def test_moving_is_not_a_stall():
    assert not fed([1.0] * 30, step=0.02).stalled(29)    # 0.38 blocks in 19 ticks
    assert fed([1.0] * 30, step=0.015).stalled(29)       # 0.285


def test_a_turn_in_place_in_the_window_is_not_a_stall_until_it_leaves_it():
    h = fed([1.0] * 5 + [0.0] + [1.0] * 30)
    assert not h.stalled(24)          # the slow command (tick 5) is in the window
    assert h.stalled(26)              # tick 5 has left it: 20 ticks of pushing on from tick 6
    h.clear()
    assert not h.stalled(26)
    h.add(26, 0.0, 0.0, 0.2)
    for t in range(27, 60):
        h.add(t, 0.0, 0.0, 1.0)
    assert not h.stalled(45)
    assert h.stalled(47)
