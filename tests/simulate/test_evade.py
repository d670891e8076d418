"""Getting out of a moving obstacle's way: the escapes of drina.simulate.evade, checked by drina.simulate.check."""

from __future__ import annotations

import numpy as np

import drina
from drina.simulate.check import run_problems
from drina.simulate.drive import simulate
from drina.simulate.evade import Evader

MM = 2.0
#: a box that comes along the robot's lane (y = 40) from the right to x = 45, and goes back (beyond the goal)
ALONG = {"polygon": [[145, 35], [155, 35], [155, 45], [145, 45]], "path": [[150, 40, 0], [45, 40, 8], [150, 40, 16]]}


def driven(problem, states, times):
    """A run that drove ``states`` (x, y, q), arriving and leaving at ``times``."""
    xs = np.array([s[0] for s in states])
    ys = np.array([s[1] for s in states])
    qs = np.array([s[2] for s in states], dtype=float)
    return drina.Plan("sim", "no_path", problem.robot, xs, ys, qs, stats={"times": times})


def test_a_box_coming_along_the_lane_of_the_standing_robot_is_evaded_aside(load):
    problem = load(moving_obstacles=[ALONG], sensor={"range": 200})
    s = problem.start
    here = (s.x, s.y, np.asarray(s.q, dtype=float))
    known = [(0, problem.surroundings.moving[0])]
    standing = driven(problem, [here], [[0.0, 20.0]])
    assert any("standing robot" in e for e in run_problems(standing, problem, sample_mm=MM))  # it would be hit
    evader = Evader(problem)
    t = 3.5
    threat = evader.threat(here, t, known, 5.0)
    assert threat is not None and threat[0] == 0 and t < threat[1] < 8
    escape = evader.best(here, t, known, evader.checker(problem.world, 0), trail=[here], ahead=None, hit=threat[1],
                         stand=15.0, span=5.0)
    assert escape is not None and escape.safe and escape.kind == "aside"
    assert len(escape.states) == len(escape.times) and escape.times[0] > t
    times = [[0.0, t]] + [[a, a] for a in escape.times[:-1]] + [[escape.times[-1], 20.0]]
    run = driven(problem, [here, *escape.states], times)
    assert run_problems(run, problem, sample_mm=MM) == []  # the escape and the wait after it are clear


def test_no_escape_is_offered_when_none_is_better_than_standing(load):
    # walls above and below the robot and behind it: it cannot get out of the lane
    walls = [[[0, 0], [160, 0], [160, 28], [0, 28]], [[0, 52], [160, 52], [160, 80], [0, 80]],
             [[0, 28], [17, 28], [17, 52], [0, 52]]]
    problem = load(obstacles=walls, moving_obstacles=[ALONG])
    s = problem.start
    here = (s.x, s.y, np.asarray(s.q, dtype=float))
    known = [(0, problem.surroundings.moving[0])]
    evader = Evader(problem)
    threat = evader.threat(here, 3.5, known, 5.0)
    assert threat is not None
    escape = evader.best(here, 3.5, known, evader.checker(problem.world, 0), trail=[here], ahead=None,
                         hit=threat[1], stand=15.0, span=5.0)
    assert escape is None


def test_a_robot_in_the_lane_of_a_box_gets_out_of_its_way_and_is_never_touched(load):
    # the box comes head-on along the robot's way to the goal, and goes back to park beyond it
    problem = load(moving_obstacles=[ALONG], sensor={"range": 60})
    run = simulate(problem)
    assert run_problems(run, problem, sample_mm=MM) == []
    assert run.solved


def test_a_box_that_stopped_on_the_goal_makes_it_unreachable_and_is_never_driven_into(load):
    # it comes along the robot's lane and stops on the goal: an obstacle like any other from then on
    stop = {"polygon": [[145, 35], [155, 35], [155, 45], [145, 45]], "path": [[150, 40, 0], [120, 40, 3]]}
    problem = load(moving_obstacles=[stop], sensor={"range": 60})
    run = simulate(problem)
    assert run.status == "no_path" and "goal 1 of 1 is no longer reachable" in run.message
    assert run_problems(run, problem, sample_mm=MM) == []
