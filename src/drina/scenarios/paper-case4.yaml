# Paper, Table I case 4 (Fig. 4): a case that in-place reconfiguration can solve
# only with a detour.
# Properties (checked by drina reproduce):
# - the robot starts as an O in a closet (34 x 40 cm) in front of a 16 x 50 cm
#   passage, as in case 1, but the closet opens backwards into a corridor 26 cm
#   wide (the O fits, no transition does) that leads to a large room 60 cm back;
# - the baseline cannot reconfigure in the closet or the corridor, so it drives
#   back to the large room, changes to I there and drives the I all the way
#   back (a detour of about 2 x 90 cm for module 1); it succeeds;
# - DRiNA* reconfigures in the closet on the move and needs no detour;
# - the O re-forms in the ample room after the passage.
format: drina-scenario/1
name: paper-case4
robot: {modules: 4, side: 10}
map:
  size: [70, 284]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 214]-[70, 284], [0, 154]-[26, 214], [0, 120]-[40, 154], [0, 70]-[16, 120], [0, 0]-[70, 70]
  obstacles:
    - [[16, 70], [70, 70], [70, 120], [16, 120]]
    - [[40, 120], [70, 120], [70, 214], [40, 214]]
    - [[26, 154], [40, 154], [40, 214], [26, 214]]
start: {x: 8, y: 127, shape: O, heading: 90}
goals:
  - {x: 30, y: 35, shape: O, heading: 90}
