# Paper, Table I case 6 (Fig. 4): a confined case that only reconfiguration on
# the move can solve.
# Properties (checked by drina reproduce):
# - the robot starts as an I in a room (60 x 60 cm) and must park as an O in a
#   closet (34 x 40 cm) behind a 16 x 60 cm tunnel;
# - the O does not fit the tunnel and the closet has no room for the predefined
#   I -> O transition: the baseline must fail;
# - DRiNA* backs into the closet with modules 3 and 4 first and folds them over
#   modules 1 and 2 while the rest of the robot leaves the tunnel.
format: drina-scenario/1
name: paper-case6
robot: {modules: 4, side: 10}
map:
  size: [154, 60]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 0]-[34, 40], [34, 0]-[94, 16], [94, 0]-[154, 60]
  obstacles:
    - [[34, 16], [94, 16], [94, 60], [34, 60]]
    - [[0, 40], [34, 40], [34, 60], [0, 60]]
start: {x: 134, y: 30, shape: I, heading: -180}
goals:
  - {x: 12, y: 7, shape: O, heading: 90}
