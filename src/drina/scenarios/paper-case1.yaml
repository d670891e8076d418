# Paper, Table I case 1 (Fig. 4): start and goal 'O', through a narrow passage,
# with too little room before the passage to change from O to I standing still.
# Properties (checked by drina reproduce):
# - the passage is 16 cm wide and 50 cm long: a straight I (10 cm) fits, an O (20 cm) does not;
# - the room before it (a closet, 34 x 40 cm) fits the O, but the predefined
#   O -> I transition needs a free half-disc of radius 22.4 cm about the hinge
#   (about 46 x 49 cm with the inflation), which it does not have, at any heading:
#   the baseline must fail (no_path, its search space exhausted);
# - DRiNA* swings modules 3 and 4 open while module 1 already drives into the
#   passage (reconfiguration on the move), so it succeeds;
# - the room after the passage is ample (70 x 70 cm): the O re-forms there.
format: drina-scenario/1
name: paper-case1
robot: {modules: 4, side: 10}
map:
  size: [154, 70]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 0]-[34, 40], [34, 0]-[84, 16], [84, 0]-[154, 70]
  obstacles:
    - [[34, 16], [84, 16], [84, 70], [34, 70]]
    - [[0, 40], [34, 40], [34, 70], [0, 70]]
start: {x: 12, y: 7, shape: O, heading: 90}
goals:
  - {x: 119, y: 30, shape: O, heading: 90}
planner: {angle_step: 5, cost: travel, weight: 3}
