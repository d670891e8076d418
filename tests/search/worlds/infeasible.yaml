format: drina-scenario/1
name: infeasible
description: 'no path: the goal lies in a sealed room'
world_family: infeasible
expect: no_path
robot: {modules: 4, side: 10}
map:
  size: [169, 94]
  resolution: 1
  inflation: 2
  obstacles:
  - - [89, 47]
    - [95, 47]
    - [95, 13]
    - [153, 13]
    - [153, 47]
    - [159, 47]
    - [159, 7]
    - [89, 7]
  - - [89, 87]
    - [159, 87]
    - [159, 47]
    - [153, 47]
    - [153, 81]
    - [95, 81]
    - [95, 47]
    - [89, 47]
start:
  x: 30
  y: 47
  q: [-180, -180, 45, 45]
goals:
- x: 124
  y: 47
  q: [90, 0, -135, -135]
planner: {angle_step: 5}
