# Held-out world (docs/worlds.md, docs/evaluation.md): nothing was tuned in it.
# A lab and four side rooms behind narrow doors (1.05 m: narrower than any door of the tuned worlds).
name: lab_doors
description: narrow-doored lab (15 x 10 m), a bench lab between four rooms, 1.05 m doors, benches, stools, shelves
bounds: [0, 0, 15, 10]
wall_height: 2.5
wall_thickness: 0.15
walls:
  - {from: [0, 0], to: [15, 0]}
  - {from: [15, 0], to: [15, 10]}
  - {from: [15, 10], to: [0, 10]}
  - {from: [0, 10], to: [0, 0]}
  - {name: lab_west, from: [5, 0], to: [5, 10], doors: [[2.0, 1.05], [7.0, 1.05]]}
  - {name: lab_east, from: [10, 0], to: [10, 10], doors: [[4.5, 1.05], [8.2, 1.05]]}
  - {name: west_rooms, from: [0, 5], to: [5, 5], doors: [[2.0, 1.05]]}
  - {name: east_rooms, from: [10, 4], to: [15, 4], doors: [[2.5, 1.05]]}
obstacles:
  - {type: table, name: bench_south, center: [7.5, 2.0], size: [2.4, 0.8], height: 0.9}
  - {type: table, name: bench_middle, center: [7.5, 5.0], size: [2.4, 0.8], height: 0.9}
  - {type: table, name: bench_north, center: [7.5, 8.0], size: [2.4, 0.8], height: 0.9}
  - {type: chair, center: [7.0, 2.75], size: [0.4, 0.4]}
  - {type: chair, center: [8.1, 5.75], size: [0.4, 0.4], yaw: 20}
  - {type: shelf, center: [7.5, 9.75], size: [2.5, 0.4]}
  - {type: cabinet, center: [5.35, 5.0], size: [0.5, 1.2]}
  - {type: desk, center: [1.5, 0.6], size: [1.6, 0.8]}
  - {type: chair, center: [1.5, 1.4], size: [0.5, 0.5]}
  - {type: cabinet, center: [4.6, 0.8], size: [0.6, 1.2]}
  - {type: table, center: [2.0, 8.5], size: [1.6, 1.0]}
  - {type: box, center: [4.3, 9.4], size: [0.8, 0.8]}
  - {type: desk, center: [13.5, 0.6], size: [1.6, 0.8]}
  - {type: box, center: [11.0, 1.0], size: [0.8, 0.8]}
  - {type: desk, center: [14.4, 7.0], size: [0.8, 1.6]}
  - {type: chair, center: [13.7, 7.0], size: [0.5, 0.5]}
  - {type: bin, center: [10.6, 9.5], radius: 0.2}
  - {type: pillar, center: [11.5, 6.0], radius: 0.2}
markers:
  A: [1.5, 3.5]
  B: [3.8, 2.0]
  C: [1.2, 6.5]
  D: [3.5, 8.0]
  E: [7.5, 0.8]
  F: [9.0, 6.5]
  G: [12.0, 2.2]
  H: [13.0, 5.5]
  I: [12.0, 8.8]
courses:
  west_rooms: [[7.0, 3.5], [3.5, 3.0], [1.5, 3.8], [1.5, 7.0], [4.0, 7.5], [7.0, 6.5]]
  east_rooms: [[7.0, 3.5], [9.0, 3.5], [12.5, 5.5], [12.0, 2.2], [12.5, 7.5], [7.5, 9.0]]
  lab_loop: [[7.0, 3.5], [9.3, 4.0], [9.3, 6.5], [5.8, 6.5], [2.0, 6.5], [3.8, 2.5], [6.0, 1.0], [9.0, 1.0]]
start:
  robot: [[6.0, 3.5, 0], [6.0, 6.5, 0]]
  interferers: [[2.5, 2.5, 0], [12.5, 7.5, 180]]
