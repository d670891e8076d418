"""A trajectory's samples as a plan for the pictures."""

from __future__ import annotations

import numpy as np
import pytest

from drina.trajectory.model import make_trajectory
from drina.trajectory.playback import sample_plan


def test_samples_become_states_with_their_times(case1) -> None:  # noqa: ANN001
    plan, problem = case1
    traj = make_trajectory(plan, problem, rate=10)
    shown, times = sample_plan(traj, plan)
    assert len(shown) == len(traj) and shown.solved
    np.testing.assert_array_equal(times, traj.t)
    np.testing.assert_allclose(shown.xs, traj.configs[:, 0])
    assert shown.segments == [(0, 0, len(traj) - 1)]
    every, t3 = sample_plan(traj, plan, every=3)
    assert t3[-1] == pytest.approx(traj.duration) and np.diff(t3)[:-1] == pytest.approx(0.3)
    assert len(every) == len(t3) == (len(traj) - 1) // 3 + 1 + ((len(traj) - 1) % 3 > 0)
