# Held-out world (docs/worlds.md, docs/evaluation.md): nothing was tuned in it.
# One open hall cluttered with seating blocks, loose and stacked chairs, boxes, tables and a pillar.
name: chair_hall
description: hall cluttered with chairs and boxes (16 x 12 m), two seating blocks with a 1.5 m aisle, loose chairs, boxes, tables, a pillar, a low screen
bounds: [0, 0, 16, 12]
wall_height: 3.0
wall_thickness: 0.15
walls:
  - {from: [0, 0], to: [16, 0]}
  - {from: [16, 0], to: [16, 12]}
  - {from: [16, 12], to: [0, 12]}
  - {from: [0, 12], to: [0, 0]}
  - {name: screen, from: [10.5, 2.6], to: [15.0, 2.6], height: 1.3, doors: [[1.6, 1.4]]}   # low screen, gap x = 12.1 .. 13.5
obstacles:
  # seating block west: 4 rows x 5 chairs
  - {type: chair, center: [6.0, 7.0], size: [0.5, 0.5]}
  - {type: chair, center: [6.6, 7.0], size: [0.5, 0.5], yaw: 5}
  - {type: chair, center: [7.2, 7.0], size: [0.5, 0.5]}
  - {type: chair, center: [7.8, 7.0], size: [0.5, 0.5], yaw: -5}
  - {type: chair, center: [8.4, 7.0], size: [0.5, 0.5]}
  - {type: chair, center: [6.0, 7.8], size: [0.5, 0.5], yaw: -5}
  - {type: chair, center: [6.6, 7.8], size: [0.5, 0.5]}
  - {type: chair, center: [7.2, 7.8], size: [0.5, 0.5], yaw: 5}
  - {type: chair, center: [7.8, 7.8], size: [0.5, 0.5]}
  - {type: chair, center: [8.4, 7.8], size: [0.5, 0.5]}
  - {type: chair, center: [6.0, 8.6], size: [0.5, 0.5]}
  - {type: chair, center: [6.6, 8.6], size: [0.5, 0.5]}
  - {type: chair, center: [7.2, 8.6], size: [0.5, 0.5], yaw: -5}
  - {type: chair, center: [7.8, 8.6], size: [0.5, 0.5]}
  - {type: chair, center: [8.4, 8.6], size: [0.5, 0.5], yaw: 5}
  - {type: chair, center: [6.0, 9.4], size: [0.5, 0.5], yaw: 5}
  - {type: chair, center: [6.6, 9.4], size: [0.5, 0.5]}
  - {type: chair, center: [7.2, 9.4], size: [0.5, 0.5]}
  - {type: chair, center: [7.8, 9.4], size: [0.5, 0.5], yaw: -5}
  - {type: chair, center: [8.4, 9.4], size: [0.5, 0.5]}
  # seating block east
  - {type: chair, center: [10.4, 7.0], size: [0.5, 0.5]}
  - {type: chair, center: [11.0, 7.0], size: [0.5, 0.5], yaw: -5}
  - {type: chair, center: [11.6, 7.0], size: [0.5, 0.5]}
  - {type: chair, center: [12.2, 7.0], size: [0.5, 0.5]}
  - {type: chair, center: [12.8, 7.0], size: [0.5, 0.5], yaw: 5}
  - {type: chair, center: [10.4, 7.8], size: [0.5, 0.5]}
  - {type: chair, center: [11.0, 7.8], size: [0.5, 0.5]}
  - {type: chair, center: [11.6, 7.8], size: [0.5, 0.5], yaw: 5}
  - {type: chair, center: [12.2, 7.8], size: [0.5, 0.5]}
  - {type: chair, center: [12.8, 7.8], size: [0.5, 0.5]}
  - {type: chair, center: [10.4, 8.6], size: [0.5, 0.5], yaw: -5}
  - {type: chair, center: [11.0, 8.6], size: [0.5, 0.5]}
  - {type: chair, center: [11.6, 8.6], size: [0.5, 0.5]}
  - {type: chair, center: [12.2, 8.6], size: [0.5, 0.5], yaw: -5}
  - {type: chair, center: [12.8, 8.6], size: [0.5, 0.5]}
  - {type: chair, center: [10.4, 9.4], size: [0.5, 0.5]}
  - {type: chair, center: [11.0, 9.4], size: [0.5, 0.5], yaw: 5}
  - {type: chair, center: [11.6, 9.4], size: [0.5, 0.5]}
  - {type: chair, center: [12.2, 9.4], size: [0.5, 0.5]}
  - {type: chair, center: [12.8, 9.4], size: [0.5, 0.5]}
  # loose and stacked chairs, boxes, tables, a pillar
  - {type: chair, center: [9.0, 4.8], size: [0.5, 0.5]}
  - {type: chair, center: [9.6, 5.0], size: [0.5, 0.5], yaw: 45}
  - {type: chair, center: [10.2, 4.6], size: [0.5, 0.5], yaw: 15}
  - {type: box, center: [3.0, 3.0], size: [0.8, 0.8]}
  - {type: box, center: [3.9, 3.2], size: [0.6, 0.6], yaw: 20}
  - {type: box, center: [8.0, 2.5], size: [1.0, 0.8]}
  - {type: box, center: [12.5, 3.5], size: [0.8, 0.8]}
  - {type: box, center: [13.2, 4.2], size: [0.6, 0.6], yaw: 30}
  - {type: box, center: [5.5, 5.0], size: [0.6, 0.6], yaw: 30}
  - {type: table, center: [2.5, 9.0], size: [1.6, 0.8]}
  - {type: chair, center: [2.0, 8.3], size: [0.5, 0.5]}
  - {type: chair, center: [3.0, 8.3], size: [0.5, 0.5], yaw: -20}
  - {type: table, center: [14.5, 10.0], size: [1.2, 1.2]}
  - {type: pillar, center: [4.5, 6.0], radius: 0.3}
  - {type: desk, center: [1.0, 4.0], size: [0.8, 1.6]}
  - {type: cabinet, center: [15.65, 5.5], size: [0.5, 1.2]}
markers:
  A: [1.5, 1.5]
  B: [6.0, 1.2]
  C: [11.0, 1.5]
  D: [14.8, 1.5]
  E: [14.8, 7.5]
  F: [9.3, 10.8]
  G: [1.5, 11.0]
  H: [5.0, 4.0]
  I: [9.3, 6.2]
courses:
  aisles: [[3.5, 6.0], [9.3, 6.2], [9.3, 10.6], [13.4, 10.9], [15.0, 8.0], [14.5, 2.0], [9.5, 1.4], [5.0, 2.0]]
  boxes: [[3.5, 6.0], [5.0, 4.0], [7.0, 1.4], [12.0, 1.9], [14.8, 5.5], [11.5, 6.2], [6.5, 6.2], [2.0, 7.4]]
  hall_loop: [[3.5, 6.0], [2.0, 10.8], [9.3, 11.0], [9.3, 6.3], [14.0, 6.0], [11.0, 1.2], [3.0, 1.5]]
start:
  robot: [[1.5, 6.0, 0], [1.5, 5.5, 10]]
  interferers: [[0.6, 9.5, -90], [0.6, 2.0, 90]]
