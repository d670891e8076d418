# The tiny case with options for the fast engine (cost: travel), which the paper engine does not take.
format: drina-scenario/1
name: tiny-travel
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
planner: {angle_step: 45, time_limit: 20, cost: travel, weight: 2}
