# A five-module robot (all-adjacent hinges) folded as a P must cross a 16 cm passage
# 50 cm long between two rooms and fold back into a P; 1 cm, 5 degrees.
format: drina-scenario/1
name: five-module
robot: {modules: 5, side: 10}
map:
  size: [180, 70]
  resolution: 1
  inflation: 2
  obstacles:
    - [[65, 0], [115, 0], [115, 27], [65, 27]]
    - [[65, 43], [115, 43], [115, 70], [65, 70]]
start: {x: 20, y: 30, shape: P}
goals:
  - {x: 145, y: 30, shape: P}
planner: {time_limit: 60}
