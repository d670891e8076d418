# An open-space move: the O-shaped four-module robot drives 40 cm to the right
# and turns its heading by 90 degrees on the way.  Nothing to squeeze through;
# the plan should be short and straight.
format: drina-scenario/1
name: open-space
robot: {modules: 4, side: 10}
map:
  size: [120, 80]
  resolution: 1
  inflation: 2
  obstacles:
    - [[55, 0], [65, 0], [65, 15], [55, 15]]
start: {x: 30, y: 40, shape: O}
goals:
  - {x: 70, y: 40, shape: O, heading: 180}
