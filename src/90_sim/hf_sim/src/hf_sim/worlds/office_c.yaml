# Office C: large open office with a pillar grid, desk islands, a glass-free meeting room and cabinets.
name: office_c
description: open office (18 x 14 m) with 6 pillars, desk islands, a walled meeting room with a doorway, cabinets
bounds: [0, 0, 18, 14]
wall_height: 2.8
walls:
  - {from: [0, 0], to: [18, 0]}
  - {from: [18, 0], to: [18, 14]}
  - {from: [18, 14], to: [0, 14]}
  - {from: [0, 14], to: [0, 0]}
  - {name: meeting_s, from: [12, 9], to: [18, 9], doors: [[1.0, 1.3]]}
  - {name: meeting_w, from: [12, 9], to: [12, 14]}
obstacles:
  - {type: pillar, center: [4.5, 4.5], radius: 0.3}
  - {type: pillar, center: [9.0, 4.5], radius: 0.3}
  - {type: pillar, center: [13.5, 4.5], radius: 0.3}
  - {type: pillar, center: [4.5, 9.5], radius: 0.3}
  - {type: pillar, center: [9.0, 9.5], radius: 0.3}
  - {type: desk, center: [6.7, 2.0], size: [1.6, 0.8]}
  - {type: desk, center: [6.7, 2.8], size: [1.6, 0.8]}
  - {type: chair, center: [5.6, 2.0], size: [0.5, 0.5], yaw: 90}
  - {type: chair, center: [7.8, 2.8], size: [0.5, 0.5], yaw: -80}
  - {type: desk, center: [11.2, 2.4], size: [0.8, 1.6]}
  - {type: chair, center: [11.2, 1.2], size: [0.5, 0.5]}
  - {type: desk, center: [6.7, 7.0], size: [1.6, 0.8]}
  - {type: desk, center: [6.7, 7.8], size: [1.6, 0.8]}
  - {type: chair, center: [8.0, 7.4], size: [0.5, 0.5], yaw: 90}
  - {type: desk, center: [2.2, 11.8], size: [1.6, 0.8], yaw: 90}
  - {type: chair, center: [3.1, 11.8], size: [0.5, 0.5]}
  - {type: table, center: [15.0, 11.6], size: [2.0, 1.0]}
  - {type: chair, center: [14.3, 10.8], size: [0.5, 0.5]}
  - {type: chair, center: [15.7, 12.4], size: [0.5, 0.5]}
  - {type: cabinet, center: [0.35, 6.0], size: [0.5, 1.8]}
  - {type: cabinet, center: [17.65, 3.0], size: [0.5, 1.8]}
  - {type: cabinet, center: [9.0, 13.65], size: [2.0, 0.5]}
  - {type: box, center: [15.8, 6.5], size: [0.8, 0.8], height: 0.8}
  - {type: bin, center: [11.5, 7.0], radius: 0.25}
  - {type: plant, center: [0.6, 13.4], radius: 0.3}
markers:
  A: [1.5, 1.5]
  B: [9.0, 1.2]
  C: [16.0, 1.5]
  D: [15.0, 7.2]
  E: [11.0, 11.8]
  F: [6.8, 11.8]
  G: [1.5, 9.0]
  H: [11.0, 6.2]
  I: [14.8, 10.2]
  J: [3.0, 6.8]
courses:
  pillars: [[4.0, 7.0], [6.8, 5.2], [11.3, 5.0], [13.5, 7.0], [10.8, 9.3], [6.8, 9.4], [2.6, 8.4]]
  meeting_room: [[4.0, 7.0], [9.0, 6.2], [13.6, 8.2], [13.8, 10.2], [16.5, 10.3], [13.2, 12.9], [12.8, 8.2], [7.0, 5.4]]
  perimeter: [[4.0, 6.6], [2.8, 2.4], [9.2, 1.2], [15.8, 1.8], [16.2, 5.0], [13.3, 8.0], [7.0, 10.8], [2.5, 9.5]]
start:
  robot: [[1.6, 6.8, 0], [2.0, 4.0, 20]]
  interferers: [[16.0, 13.0, 180], [16.5, 8.0, 90]]
