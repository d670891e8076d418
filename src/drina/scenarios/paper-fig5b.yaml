# Paper, Fig. 5(b): a complex environment, a mission over four waypoints with a
# different shape at each: Z at L1 (heading 180, the paper's vector), then I
# at L2, then O at L3 (heading 90), then O at L4 (heading 270).  The paper's I
# and O vectors for this figure are not valid states (docs/kinematics.md);
# this uses drina's named shapes with the paper's headings where they exist.
# Properties (checked by drina reproduce):
# - L1 is in a large room (100 x 106 cm, one pillar), L2 inside a 16 x 60 cm
#   tunnel that climbs from the room, L3 in the closet (40 x 34 cm) at the
#   tunnel's top, L4 back in the large room;
# - the baseline can change Z -> I standing still in the large room and reach
#   L2, but it cannot fold the I into an O in the closet (no room for the
#   predefined transition) and the O does not fit the tunnel: it must fail;
# - DRiNA* folds into the O while it leaves the tunnel into the closet (modules
#   3 and 4 first), and unfolds again on its way back down.
format: drina-scenario/1
name: paper-fig5b
robot: {modules: 4, side: 10}
map:
  size: [100, 200]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 166]-[40, 200], [0, 106]-[16, 166], [0, 0]-[100, 106]
  # minus the pillars: [40, 60]-[60, 75]
  obstacles:
    - [[40, 60], [60, 60], [60, 75], [40, 75]]
    - [[16, 106], [100, 106], [100, 166], [16, 166]]
    - [[40, 166], [100, 166], [100, 200], [40, 200]]
start: {x: 15, y: 15, shape: Z, heading: -180}
goals:
  - {x: 8, y: 120, shape: I, heading: 90}
  - {x: 8, y: 173, shape: O, heading: 90}
  - {x: 85, y: 45, shape: O, heading: -90}
