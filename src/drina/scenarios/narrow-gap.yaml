# A shape change to pass a narrow gap: a wall 20 cm thick splits the map, with
# one 16 cm gap in it (12 cm after 2 cm inflation on each side).  The 20 x 20 O
# does not fit; a 10 cm wide straight I does.  The robot starts and ends as an
# O, so it must reconfigure to pass and reconfigure back.  A coarse lattice
# (5 cm grid, 45 degree hinge steps) keeps the paper-faithful planner to a few
# seconds, with the heuristic weighted by 3 (the paper notes that its outer A*
# behaves almost like a greedy best-first search).
format: drina-scenario/1
name: narrow-gap
robot: {modules: 4, side: 10}
map:
  size: [160, 80]
  resolution: 5
  inflation: 2
  obstacles:
    - [[70, 0], [90, 0], [90, 32], [70, 32]]
    - [[70, 48], [90, 48], [90, 80], [70, 80]]
start: {x: 30, y: 40, shape: O}
goals:
  - {x: 130, y: 40, shape: O}
planner: {angle_step: 45, time_limit: 60, weight: 3}
