# Paper, Fig. 6: scalability, a three-module robot (two adjacent hinges) in a
# confined environment sized for it.  Shapes: I, L (q2 = -180: an L-tromino), V.
# Properties (checked by drina reproduce):
# - the robot starts as an L in a closet (30 x 30 cm) in front of a 16 x 40 cm
#   passage (an I fits, the 20 x 20 L does not) and must reach an L in the room
#   after it;
# - the paper runs no existing method on three modules; the baseline's result
#   is for information only.
format: drina-scenario/1
name: paper-fig6-n3
robot: {modules: 3, side: 10}
map:
  size: [130, 60]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 0]-[30, 30], [30, 0]-[70, 16], [70, 0]-[130, 60]
  obstacles:
    - [[30, 16], [70, 16], [70, 60], [30, 60]]
    - [[0, 30], [30, 30], [30, 60], [0, 60]]
start: {x: 7, y: 7, shape: L, heading: -180}
goals:
  - {x: 95, y: 25, shape: L, heading: -180}
