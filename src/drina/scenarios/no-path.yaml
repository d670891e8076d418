# No path: the only opening in the wall is 8 cm wide (4 cm after inflation),
# narrower than a single 10 cm module, so no shape of the robot can pass.
# drina reports no_path at once: even one module alone cannot reach the goal.
format: drina-scenario/1
name: no-path
robot: {modules: 4, side: 10}
map:
  size: [160, 80]
  resolution: 1
  inflation: 2
  obstacles:
    - [[70, 0], [90, 0], [90, 36], [70, 36]]
    - [[70, 44], [90, 44], [90, 80], [70, 80]]
start: {x: 30, y: 40, shape: O}
goals:
  - {x: 130, y: 40, shape: O}
