# Paper, Fig. 6: scalability, a five-module robot (four adjacent hinges) in a
# confined environment sized for it.  Shapes: I, P, L, U.
# Properties (checked by drina reproduce):
# - the robot starts folded as a P in a room 65 x 70 cm and must cross a 16 x 50
#   cm passage (only a straight chain fits) into a second room of that size and
#   fold into a U there;
# - the paper runs no existing method on five modules; the baseline's result is
#   for information only.
format: drina-scenario/1
name: paper-fig6-n5
robot: {modules: 5, side: 10}
map:
  size: [180, 70]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 0]-[65, 70], [65, 27]-[115, 43], [115, 0]-[180, 70]
  obstacles:
    - [[65, 0], [115, 0], [115, 27], [65, 27]]
    - [[65, 43], [115, 43], [115, 70], [65, 70]]
start: {x: 20, y: 30, shape: P, heading: 0}
goals:
  - {x: 150, y: 30, shape: U, heading: 0}
