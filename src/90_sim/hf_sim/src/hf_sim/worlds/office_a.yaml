# Office A: two rooms joined by a doorway and an open passage, meeting table, desk rows, cabinets, pillars.
name: office_a
description: two-room office (14 x 10 m), doorway + open passage, meeting table, desks, cabinets, 2 pillars
bounds: [0, 0, 14, 10]
wall_height: 2.5
wall_thickness: 0.15
walls:
  - {from: [0, 0], to: [14, 0]}
  - {from: [14, 0], to: [14, 10]}
  - {from: [14, 10], to: [0, 10]}
  - {from: [0, 10], to: [0, 0]}
  - {name: partition, from: [7, 0], to: [7, 6.2], doors: [[1.8, 1.4]]}   # doorway y = 1.8 .. 3.2
obstacles:
  - {type: table, center: [3.6, 2.6], size: [1.8, 1.0]}
  - {type: chair, center: [3.0, 1.7], size: [0.5, 0.5]}
  - {type: chair, center: [4.2, 1.7], size: [0.5, 0.5]}
  - {type: chair, center: [3.0, 3.5], size: [0.5, 0.5], yaw: 10}
  - {type: chair, center: [4.2, 3.5], size: [0.5, 0.5], yaw: -15}
  - {type: desk, center: [1.6, 7.8], size: [1.6, 0.8]}
  - {type: desk, center: [3.4, 7.8], size: [1.6, 0.8]}
  - {type: desk, center: [5.2, 7.8], size: [1.4, 0.8]}
  - {type: chair, center: [1.6, 7.0], size: [0.5, 0.5]}
  - {type: chair, center: [3.4, 7.05], size: [0.5, 0.5], yaw: 20}
  - {type: cabinet, center: [0.35, 4.2], size: [0.5, 1.4]}
  - {type: cabinet, center: [6.6, 4.8], size: [0.5, 1.0]}
  - {type: cabinet, center: [13.65, 5.0], size: [0.5, 1.6]}
  - {type: shelf, center: [10.5, 9.65], size: [2.0, 0.4]}
  - {type: pillar, center: [10.0, 3.0], radius: 0.25}
  - {type: pillar, center: [10.0, 6.8], radius: 0.25}
  - {type: desk, center: [12.4, 8.3], size: [1.6, 0.8]}
  - {type: chair, center: [12.4, 7.5], size: [0.5, 0.5]}
  - {type: desk, center: [12.6, 1.4], size: [0.8, 1.6]}
  - {type: bin, center: [8.0, 0.45], radius: 0.2}
  - {type: plant, center: [7.6, 9.4], radius: 0.3}
markers:
  A: [1.4, 1.2]
  B: [5.6, 5.4]
  C: [1.2, 9.2]
  D: [8.6, 1.4]
  E: [11.8, 3.4]
  F: [12.2, 6.2]
  G: [8.8, 8.4]
  H: [9.0, 4.9]
  I: [5.0, 9.2]
courses:
  loop_door: [[5.0, 5.2], [6.0, 2.5], [8.5, 2.5], [11.5, 4.8], [8.8, 8.3], [6.0, 7.0], [3.0, 5.6]]
  zigzag: [[5.2, 4.8], [8.5, 6.5], [11.8, 3.2], [8.4, 1.2], [6.0, 2.4], [1.5, 1.0], [1.2, 5.5]]
  desks: [[4.8, 6.0], [6.6, 8.8], [11.0, 7.4], [12.8, 5.5], [9.0, 4.6], [6.4, 6.6], [2.4, 6.2]]
start:
  robot: [[1.6, 5.4, 0], [2.0, 5.0, 10]]
  interferers: [[12.0, 5.4, 180], [11.6, 1.0, 90]]
