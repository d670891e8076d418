# Paper, Fig. 5(a): a complex environment with many confined spaces; the robot
# starts as an O at L1 and must reach L2 as an O.
# Properties (checked by drina reproduce):
# - L1 is a closet (34 x 40 cm) in front of a 16 x 50 cm passage P1, as in case 1:
#   no room there for the predefined O -> I transition, so the baseline must fail;
# - P1 opens into a large room (106 x 70 cm, one pillar), from whose ceiling a
#   second 16 cm passage P2 (50 cm) climbs to L2, another closet (40 x 34 cm):
#   the robot must enter it as an I, modules 3 and 4 first, and fold into an O
#   while it leaves P2 (as in case 6);
# - DRiNA* reconfigures on the move at both closets.
format: drina-scenario/1
name: paper-fig5a
robot: {modules: 4, side: 10}
map:
  size: [190, 154]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 0]-[34, 40], [34, 0]-[84, 16], [84, 0]-[190, 70], [150, 70]-[166, 120], [150, 120]-[190, 154]
  # minus the pillars: [110, 35]-[125, 50]
  obstacles:
    - [[34, 16], [84, 16], [84, 154], [34, 154]]
    - [[110, 35], [125, 35], [125, 50], [110, 50]]
    - [[0, 40], [34, 40], [34, 154], [0, 154]]
    - [[84, 70], [150, 70], [150, 154], [84, 154]]
    - [[166, 70], [190, 70], [190, 120], [166, 120]]
start: {x: 12, y: 7, shape: O, heading: 90}
goals:
  - {x: 157, y: 142, shape: O, heading: 0}
planner: {angle_step: 5, cost: travel, weight: 3}
