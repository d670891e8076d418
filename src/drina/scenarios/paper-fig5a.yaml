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
  size: [154, 190]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 156]-[40, 190], [0, 106]-[16, 156], [0, 0]-[70, 106], [70, 24]-[120, 40], [120, 0]-[154, 40]
  # minus the pillars: [35, 65]-[50, 80]
  obstacles:
    - [[70, 0], [120, 0], [120, 24], [70, 24]]
    - [[70, 40], [154, 40], [154, 190], [70, 190]]
    - [[35, 65], [50, 65], [50, 80], [35, 80]]
    - [[16, 106], [70, 106], [70, 156], [16, 156]]
    - [[40, 156], [70, 156], [70, 190], [40, 190]]
start: {x: 8, y: 163, shape: O, heading: 90}
goals:
  - {x: 142, y: 33, shape: O, heading: -90}
