# Paper, Fig. 6: scalability, a two-module robot (one adjacent hinge) in a
# confined environment sized for it.  Shapes: I (straight) and V (q2 = -90, the
# two modules touching at a corner).
# Properties (checked by drina reproduce):
# - the robot starts as a V in a closet (26 x 26 cm) in front of a passage 15 cm
#   wide and 40 cm long (an I, 10 cm wide, fits; the V, 20 cm, does not) and
#   must reach a V in the room after it;
# - the paper runs no existing method on two modules; the baseline's result is
#   for information only.
format: drina-scenario/1
name: paper-fig6-n2
robot: {modules: 2, side: 10}
map:
  size: [126, 60]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 0]-[26, 26], [26, 0]-[66, 15], [66, 0]-[126, 60]
  obstacles:
    - [[26, 15], [66, 15], [66, 60], [26, 60]]
    - [[0, 26], [26, 26], [26, 60], [0, 60]]
start: {x: 17, y: 7, shape: V, heading: -180}
goals:
  - {x: 103, y: 25, shape: V, heading: -180}
