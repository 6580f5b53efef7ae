# Held-out world (docs/worlds.md, docs/evaluation.md): nothing was tuned in it.
# A 2 m corridor along the building with three side rooms on each side, 1.4 m doorways.
name: corridor_rooms
description: corridor with side rooms (20 x 10 m), a 2 m corridor, six rooms behind 1.4 m doorways, desks, tables, cabinets
bounds: [0, 0, 20, 10]
wall_height: 2.5
wall_thickness: 0.15
walls:
  - {from: [0, 0], to: [20, 0]}
  - {from: [20, 0], to: [20, 10]}
  - {from: [20, 10], to: [0, 10]}
  - {from: [0, 10], to: [0, 0]}
  - {name: corridor_south, from: [0, 4], to: [20, 4], doors: [[2.4, 1.4], [9.4, 1.4], [15.9, 1.4]]}
  - {name: corridor_north, from: [0, 6], to: [20, 6], doors: [[3.9, 1.4], [10.9, 1.4], [17.4, 1.4]]}
  - {name: south_a, from: [7, 0], to: [7, 4]}
  - {name: south_b, from: [13, 0], to: [13, 4]}
  - {name: north_a, from: [6.5, 6], to: [6.5, 10]}
  - {name: north_b, from: [14, 6], to: [14, 10]}
obstacles:
  - {type: desk, center: [4.5, 1.0], size: [1.6, 0.8]}
  - {type: chair, center: [4.5, 1.8], size: [0.5, 0.5], yaw: 15}
  - {type: cabinet, center: [0.35, 2.5], size: [0.5, 1.2]}
  - {type: table, center: [11.2, 1.2], size: [1.2, 0.8]}
  - {type: chair, center: [11.2, 2.0], size: [0.5, 0.5]}
  - {type: desk, center: [18.8, 2.0], size: [0.8, 1.6]}
  - {type: shelf, center: [15.5, 0.3], size: [2.0, 0.4]}
  - {type: desk, center: [1.5, 9.2], size: [1.6, 0.8]}
  - {type: chair, center: [1.5, 8.4], size: [0.5, 0.5], yaw: -10}
  - {type: table, center: [9.0, 8.5], size: [1.6, 1.0]}
  - {type: chair, center: [9.0, 7.7], size: [0.5, 0.5]}
  - {type: cabinet, center: [19.65, 8.0], size: [0.5, 1.4]}
  - {type: box, center: [15.0, 9.3], size: [0.8, 0.8]}
  - {type: bin, center: [12.5, 5.65], radius: 0.2}
  - {type: plant, center: [6.0, 4.4], radius: 0.25}
  - {type: pillar, center: [14.5, 2.8], radius: 0.2}
markers:
  A: [2.0, 1.5]
  B: [5.5, 2.6]
  C: [10.0, 1.5]
  D: [16.5, 2.0]
  E: [3.0, 8.5]
  F: [10.5, 8.0]
  G: [17.0, 8.5]
  H: [8.0, 5.0]
  I: [14.5, 5.0]
courses:
  south_rooms: [[3.5, 5.0], [3.0, 2.6], [5.6, 2.4], [3.2, 3.0], [4.0, 5.0], [10.1, 5.0], [10.0, 2.6], [8.4, 2.0]]
  north_rooms: [[3.5, 5.0], [4.6, 5.1], [4.4, 7.6], [3.0, 8.2], [4.6, 7.2], [5.5, 5.0], [11.6, 5.1], [11.8, 7.6], [12.6, 8.6]]
  long_corridor: [[3.5, 5.0], [9.0, 5.0], [16.6, 5.0], [16.6, 2.6], [17.4, 1.5]]
start:
  robot: [[1.5, 5.0, 0], [2.0, 4.9, 5]]
  interferers: [[10.0, 2.2, 90], [10.0, 8.8, -90]]
