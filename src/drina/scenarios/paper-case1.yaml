# Paper, Table I case 1 (Fig. 4): start and goal 'O', through a narrow passage,
# with too little room before the passage to change from O to I standing still.
# Properties (checked by drina reproduce):
# - the passage is 16 cm wide and 50 cm long: a straight I (10 cm) fits, an O (20 cm) does not;
# - the room before it (a closet, 34 x 40 cm) fits the O, but the predefined
#   O -> I transition swings modules 3 and 4 through a half-disc of radius
#   22.4 cm about hinge 3, which does not fit at any heading (a 40 cm wide room
#   in front of this passage must be about 50 cm deep for it): the baseline
#   must fail (no_path, its search space exhausted);
# - DRiNA* swings modules 3 and 4 open while module 1 already drives into the
#   passage (reconfiguration on the move), so it succeeds;
# - the room after the passage is ample (70 x 70 cm): the O re-forms there.
format: drina-scenario/1
name: paper-case1
robot: {modules: 4, side: 10}
map:
  size: [70, 154]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 120]-[40, 154], [0, 70]-[16, 120], [0, 0]-[70, 70]
  obstacles:
    - [[16, 70], [70, 70], [70, 120], [16, 120]]
    - [[40, 120], [70, 120], [70, 154], [40, 154]]
start: {x: 8, y: 127, shape: O, heading: 90}
goals:
  - {x: 30, y: 35, shape: O, heading: 90}
