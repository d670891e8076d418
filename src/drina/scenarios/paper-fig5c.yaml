# Paper, Fig. 5(c): a complex environment, a mission over four waypoints: L at
# L1 (heading 180), O at L2 (heading 270), O at L3 (heading 180), L at L4
# (heading 180): the paper's vectors for this figure.
# Properties (checked by drina reproduce):
# - L1 and L4 are in a large room (106 x 110 cm); L2 is a closet (40 x 34 cm)
#   at the bottom of a 16 x 60 cm tunnel down from the room's floor, L3 another
#   closet (34 x 40 cm) at the end of a 16 x 60 cm tunnel from the room's west wall;
# - neither closet has room for a predefined I -> O transition and the O does
#   not fit the tunnels: the baseline must fail;
# - DRiNA* folds into the O while it leaves each tunnel and unfolds on the way out.
format: drina-scenario/1
name: paper-fig5c
robot: {modules: 4, side: 10}
map:
  size: [206, 210]
  resolution: 1
  inflation: 2
  # free space (for reading): [100, 100]-[206, 210], [144, 40]-[160, 100], [120, 6]-[160, 40], [40, 110]-[100, 126], [6, 110]-[40, 150]
  obstacles:
    - [[0, 0], [206, 0], [206, 6], [0, 6]]
    - [[0, 6], [120, 6], [120, 100], [0, 100]]
    - [[160, 6], [206, 6], [206, 100], [160, 100]]
    - [[120, 40], [144, 40], [144, 100], [120, 100]]
    - [[0, 100], [100, 100], [100, 110], [0, 110]]
    - [[0, 110], [6, 110], [6, 210], [0, 210]]
    - [[40, 126], [100, 126], [100, 210], [40, 210]]
    - [[6, 150], [40, 150], [40, 210], [6, 210]]
start: {x: 145, y: 165, shape: L, heading: -180}
goals:
  - {x: 152, y: 33, shape: O, heading: -90}
  - {x: 33, y: 118, shape: O, heading: -180}
  - {x: 185, y: 185, shape: L, heading: -180}
