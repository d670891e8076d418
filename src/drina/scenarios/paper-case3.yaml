# Paper, Table I case 3 (Fig. 4): start and goal 'L', confined.  The paper's L
# vector [90, 0, 45, 135] is not a valid state (docs/kinematics.md); this uses
# drina's L [180, 0, 45, 45]: three modules in a row, module 4 bent down.
# Properties (checked by drina reproduce):
# - the L starts at the mouth of a 16 cm passage that runs along the ceiling,
#   module 1 already inside it, modules 2 to 4 in a shallow closet (24 cm deep,
#   34 cm high);
# - to enter, module 4 must straighten (L -> I): standing still its far corner
#   sweeps 14.1 cm about the hinge, behind the module in front of it, which
#   needs a closet at least 28.2 cm deep: the baseline must fail;
# - DRiNA* straightens module 4 while it advances, so it succeeds;
# - the L re-forms in the ample room (70 x 70 cm) after the passage.
format: drina-scenario/1
name: paper-case3
robot: {modules: 4, side: 10}
map:
  size: [144, 70]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 36]-[24, 70], [24, 54]-[74, 70], [74, 0]-[144, 70]
  obstacles:
    - [[0, 0], [74, 0], [74, 36], [0, 36]]
    - [[24, 36], [74, 36], [74, 54], [24, 54]]
start: {x: 29, y: 63, shape: L, heading: -180}
goals:
  - {x: 119, y: 45, shape: L, heading: -180}
