# Case-1-like (the paper's Fig. 4(a) in spirit): the O-shaped four-module robot must
# pass a 16 cm passage 60 cm long (12 cm free after 2 cm inflation each side), so it
# turns into an I on the way in and back into an O on the way out; 1 cm, 5 degrees.
format: drina-scenario/1
name: case1-like
robot: {modules: 4, side: 10}
map:
  size: [160, 60]
  resolution: 1
  inflation: 2
  obstacles:
    - [[50, 0], [110, 0], [110, 22], [50, 22]]
    - [[50, 38], [110, 38], [110, 60], [50, 60]]
start: {x: 20, y: 25, shape: O}
goals:
  - {x: 135, y: 25, shape: O}
planner: {time_limit: 60}
