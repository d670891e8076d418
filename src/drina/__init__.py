"""drina: path planning for reconfigurable chain-of-squares robots (DRiNA* and beyond).

Three lines from a scenario to a plan file::

    import drina
    plan = drina.plan(drina.load_scenario("narrow-gap"))
    plan.save("narrow-gap.plan.json")
"""

import drina.baseline  # noqa: F401  (registers the baseline engines)
from drina.errors import DrinaError, InputError
from drina.generator import generate
from drina.plan import Plan
from drina.planner import ENGINES, Planner, plan, register_engine
from drina.problem import Limits, Pose, Problem
from drina.robot import Robot
from drina.scenario import load_scenario, shipped_scenarios
from drina.world.collision import CollisionChecker
from drina.world.map import Map

__version__ = "0.1.0"

__all__ = [
    "ENGINES",
    "CollisionChecker",
    "DrinaError",
    "InputError",
    "Limits",
    "Map",
    "Plan",
    "Planner",
    "Pose",
    "Problem",
    "Robot",
    "generate",
    "load_scenario",
    "plan",
    "register_engine",
    "shipped_scenarios",
]
