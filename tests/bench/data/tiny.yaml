# A tiny case for the bench tests: a two-module robot steps 10 cm to the right
# and turns a quarter turn, past one small obstacle.  Solved in well under a
# second by every drina engine.
format: drina-scenario/1
name: tiny
robot: {modules: 2, side: 10}
map:
  size: [80, 60]
  resolution: 5
  inflation: 2
  obstacles:
    - [[50, 0], [60, 0], [60, 10], [50, 10]]
start: {x: 20, y: 30, q: [0, 0]}
goals:
  - {x: 30, y: 30, q: [90, 0]}
planner: {angle_step: 45, time_limit: 20}
