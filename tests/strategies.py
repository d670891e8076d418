"""Hypothesis strategies for robots and states, shared by the tests."""

from __future__ import annotations

from hypothesis import strategies as st

from drina.robot import ADJACENT, DIAGONAL, Robot


@st.composite
def robots(draw: st.DrawFn, max_modules: int = 6) -> Robot:
    n = draw(st.integers(2, max_modules))
    hinges = tuple(draw(st.sampled_from((ADJACENT, DIAGONAL))) for _ in range(n - 1))
    side = draw(st.sampled_from((1.0, 5.0, 10.0)))
    return Robot(n, side, hinges)


@st.composite
def angles(draw: st.DrawFn, robot: Robot) -> tuple[float, ...]:
    q1 = draw(st.floats(-180, 180, allow_nan=False))
    rest = [draw(st.floats(lo, hi, allow_nan=False)) for lo, hi in robot.joint_limits]
    return (q1, *rest)
