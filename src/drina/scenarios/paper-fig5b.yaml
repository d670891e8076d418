# Paper, Fig. 5(b): a complex environment, a mission over four waypoints with a
# different shape at each: Z at L1, then I at L2, then O at L3, then O at L4
# turned by 180 degrees (the paper's I and O vectors there are not valid
# states, docs/kinematics.md; this uses drina's named shapes).
# Properties (checked by drina reproduce):
# - L1 is in a large room (106 x 100 cm, one pillar), L2 inside a 16 x 60 cm
#   tunnel, L3 in the closet (34 x 40 cm) at the tunnel's far end, L4 back in
#   the large room;
# - the baseline can change Z -> I standing still in the large room and reach
#   L2, but it cannot fold the I into an O in the closet (no room for the
#   predefined transition) and the O does not fit the tunnel: it must fail;
# - DRiNA* folds into the O while it backs out of the tunnel into the closet,
#   and unfolds again on its way out.
format: drina-scenario/1
name: paper-fig5b
robot: {modules: 4, side: 10}
map:
  size: [200, 100]
  resolution: 1
  inflation: 2
  # free space (for reading): [0, 0]-[34, 40], [34, 0]-[94, 16], [94, 0]-[200, 100]
  # minus the pillars: [125, 40]-[140, 60]
  obstacles:
    - [[34, 16], [94, 16], [94, 100], [34, 100]]
    - [[0, 40], [34, 40], [34, 100], [0, 100]]
    - [[125, 40], [140, 40], [140, 60], [125, 60]]
start: {x: 175, y: 15, shape: Z, heading: -180}
goals:
  - {x: 80, y: 8, shape: I, heading: -180}
  - {x: 12, y: 7, shape: O, heading: 90}
  - {x: 165, y: 85, shape: O, heading: -90}
planner: {angle_step: 5, cost: travel, weight: 3}
