# An eight-module robot folded into a 2 x 4 block (a hairpin, "U") must cross a
# 16 cm passage 60 cm long between two rooms sized for its 80 cm straight form, and
# fold back; 1 cm, 5 degrees, with the linear successor set "local" (224 moves, not 32,804).
format: drina-scenario/1
name: eight-module
robot:
  modules: 8
  side: 10
  shapes: {U: [0, 0, 0, 0, -180, 0, 0, 0]}
map:
  size: [260, 100]
  resolution: 1
  inflation: 2
  obstacles:
    - [[100, 0], [160, 0], [160, 42], [100, 42]]
    - [[100, 58], [160, 58], [160, 100], [100, 100]]
start: {x: 25, y: 45, shape: U}
goals:
  - {x: 195, y: 45, shape: U}
planner: {time_limit: 60, successors: local}
