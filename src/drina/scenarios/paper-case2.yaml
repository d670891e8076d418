# Paper, Table I case 2 (Fig. 4): the task of case 1 (O to O through the same
# 16 x 50 cm passage) with ample room on both sides.
# Properties (checked by drina reproduce):
# - both rooms are 70 x 70 cm, room enough for the predefined O -> I and I -> O
#   transitions standing still, so the baseline succeeds too;
# - DRiNA* reconfigures while it moves, which costs less module travel (the
#   paper: the existing methods used 7 to 17 % more).
format: drina-scenario/1
name: paper-case2
robot: {modules: 4, side: 10}
map:
  size: [70, 190]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 120]-[70, 190], [0, 70]-[16, 120], [0, 0]-[70, 70]
  obstacles:
    - [[16, 70], [70, 70], [70, 120], [16, 120]]
start: {x: 8, y: 127, shape: O, heading: 90}
goals:
  - {x: 30, y: 35, shape: O, heading: 90}
