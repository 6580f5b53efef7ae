# Office B: open-plan office with cubicle rows, a corridor along the north side, kitchen corner.
name: office_b
description: open-plan office (16 x 12 m) with cubicle desk rows, cabinets, a corridor wall with two doorways
bounds: [0, 0, 16, 12]
wall_height: 2.6
walls:
  - {from: [0, 0], to: [16, 0]}
  - {from: [16, 0], to: [16, 12]}
  - {from: [16, 12], to: [0, 12]}
  - {from: [0, 12], to: [0, 0]}
  - {name: corridor, from: [0, 9.5], to: [16, 9.5], doors: [[2.5, 1.4], [11.0, 1.6]]}
  - {name: cubicle1, from: [4.0, 2.0], to: [4.0, 4.2], thickness: 0.06, height: 1.3}
  - {name: cubicle2, from: [9.0, 2.0], to: [9.0, 4.2], thickness: 0.06, height: 1.3}
  - {name: cubicle3, from: [4.0, 6.0], to: [4.0, 7.6], thickness: 0.06, height: 1.3}
  - {name: cubicle4, from: [9.0, 6.0], to: [9.0, 7.6], thickness: 0.06, height: 1.3}
obstacles:
  - {type: desk, center: [3.2, 2.6], size: [1.4, 0.7]}
  - {type: desk, center: [4.8, 2.6], size: [1.4, 0.7]}
  - {type: desk, center: [8.2, 2.6], size: [1.4, 0.7]}
  - {type: desk, center: [9.8, 2.6], size: [1.4, 0.7]}
  - {type: chair, center: [3.2, 3.4], size: [0.5, 0.5]}
  - {type: chair, center: [4.8, 3.45], size: [0.5, 0.5], yaw: 25}
  - {type: chair, center: [8.2, 3.4], size: [0.5, 0.5]}
  - {type: chair, center: [9.8, 3.4], size: [0.5, 0.5], yaw: -20}
  - {type: desk, center: [3.2, 7.0], size: [1.4, 0.7]}
  - {type: desk, center: [4.8, 7.0], size: [1.4, 0.7]}
  - {type: desk, center: [8.2, 7.0], size: [1.4, 0.7]}
  - {type: desk, center: [9.8, 7.0], size: [1.4, 0.7]}
  - {type: chair, center: [3.2, 6.2], size: [0.5, 0.5]}
  - {type: chair, center: [9.8, 6.2], size: [0.5, 0.5]}
  - {type: cabinet, center: [15.65, 3.0], size: [0.5, 1.6]}
  - {type: cabinet, center: [15.65, 5.0], size: [0.5, 1.6]}
  - {type: cabinet, center: [0.35, 5.0], size: [0.5, 1.2]}
  - {type: table, center: [13.5, 7.2], size: [1.2, 1.2]}
  - {type: chair, center: [12.6, 7.2], size: [0.5, 0.5], yaw: 90}
  - {type: pillar, center: [6.5, 4.8], radius: 0.3}
  - {type: pillar, center: [13.0, 1.5], radius: 0.3}
  - {type: shelf, center: [7.0, 11.75], size: [2.4, 0.4]}
  - {type: plant, center: [15.5, 11.5], radius: 0.3}
markers:
  A: [1.2, 1.2]
  B: [6.5, 1.0]
  C: [12.0, 3.2]
  D: [14.6, 8.6]
  E: [6.5, 8.4]
  F: [1.4, 8.3]
  G: [3.5, 10.8]
  H: [12.5, 10.8]
  I: [11.4, 5.2]
courses:
  corridor_loop: [[4.0, 5.0], [6.5, 6.0], [11.8, 8.8], [11.8, 10.6], [5.0, 10.7], [3.2, 10.5], [3.2, 8.6], [1.3, 6.0]]
  cubicles: [[4.0, 5.0], [11.0, 4.8], [11.2, 1.0], [6.5, 1.2], [6.5, 5.6], [1.6, 4.6]]
  long_walk: [[4.2, 4.9], [14.4, 4.4], [14.5, 8.6], [11.6, 8.9], [11.8, 10.7], [2.0, 10.8]]
start:
  robot: [[1.8, 4.9, 0], [1.6, 4.2, 0]]
  interferers: [[8.0, 10.8, 0], [14.5, 10.8, 180]]
