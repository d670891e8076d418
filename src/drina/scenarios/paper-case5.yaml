# Paper, Table I case 5 (Fig. 4): a confined case that only reconfiguration on
# the move can solve.
# Properties (checked by drina reproduce):
# - the robot starts as an O in a closet (34 x 40 cm) and must reach the end of
#   a 16 cm wide dead-end tunnel, 60 cm long, as an I (an inspection task);
# - the closet has no room for the predefined O -> I transition and the O does
#   not fit the tunnel: the baseline must fail;
# - DRiNA* enters the tunnel while it unfolds.
format: drina-scenario/1
name: paper-case5
robot: {modules: 4, side: 10}
map:
  size: [40, 94]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 60]-[40, 94], [0, 0]-[16, 60]
  obstacles:
    - [[16, 0], [40, 0], [40, 60], [16, 60]]
start: {x: 8, y: 67, shape: O, heading: 90}
goals:
  - {x: 8, y: 7, shape: I, heading: 90}
