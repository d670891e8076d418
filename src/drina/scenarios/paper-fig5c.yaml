# Paper, Fig. 5(c): a complex environment, a mission over four waypoints: L at
# L1, O at L2 (heading 270), O at L3 (heading 180), L at L4 (heading 180), the
# paper's vectors for this figure.
# Properties (checked by drina reproduce):
# - L1 and L4 are in a large room (106 x 110 cm); L2 is a closet (34 x 40 cm)
#   at the end of a 16 x 60 cm tunnel along the ceiling, L3 another closet at
#   the end of a 16 x 60 cm tunnel down from the room's floor;
# - neither closet has room for a predefined I -> O transition and the O does
#   not fit the tunnels: the baseline must fail;
# - DRiNA* folds into the O while it leaves each tunnel and unfolds on the way out.
format: drina-scenario/1
name: paper-fig5c
robot: {modules: 4, side: 10}
map:
  size: [230, 210]
  resolution: 1
  inflation: 2
  # free space (for reading): [30, 100]-[136, 210], [136, 194]-[196, 210], [196, 170]-[230, 210], [84, 40]-[100, 100], [60, 6]-[100, 40]
  obstacles:
    - [[0, 0], [230, 0], [230, 6], [0, 6]]
    - [[0, 6], [60, 6], [60, 100], [0, 100]]
    - [[100, 6], [230, 6], [230, 100], [100, 100]]
    - [[60, 40], [84, 40], [84, 100], [60, 100]]
    - [[0, 100], [30, 100], [30, 210], [0, 210]]
    - [[136, 100], [230, 100], [230, 170], [136, 170]]
    - [[136, 170], [196, 170], [196, 194], [136, 194]]
start: {x: 75, y: 145, shape: L, heading: -180}
goals:
  - {x: 218, y: 203, shape: O, heading: -90}
  - {x: 93, y: 18, shape: O, heading: -180}
  - {x: 115, y: 165, shape: L, heading: -180}
planner: {angle_step: 5, cost: travel, weight: 3}
