"""Maps and collision checking."""

from drina.world.collision import CollisionChecker
from drina.world.map import Map

__all__ = ["CollisionChecker", "Map"]
