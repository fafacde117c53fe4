# Three rooms of 30 m2 each (90 m2 in all) joined by two doors, for room splitting at door nodes
# and next-closest-room-first ordering. Room A (south-west) opens east to room B and north to
# room C. Format: docs/world_format.md.
name: three_rooms
floor: {color: [128, 116, 100]}
ceiling: {height: 2.6}

walls:
  - {id: south, from: [0, 0], to: [12, 0], color: [222, 218, 206]}
  - {id: east_b, from: [12, 0], to: [12, 5], color: [205, 214, 222]}
  - {id: north_b, from: [12, 5], to: [6, 5], color: [222, 218, 206]}
  - {id: east_c, from: [6, 5], to: [6, 10], color: [214, 222, 205]}
  - {id: north_c, from: [6, 10], to: [0, 10], color: [222, 218, 206]}
  - {id: west, from: [0, 10], to: [0, 0], color: [214, 208, 196]}
  # A | B, door gap 2.05..2.95
  - {id: ab_south, from: [6, 0], to: [6, 2.05], color: [230, 226, 214]}
  - {id: ab_north, from: [6, 2.95], to: [6, 5], color: [230, 226, 214]}
  # A / C, door gap 2.55..3.45
  - {id: ac_west, from: [0, 5], to: [2.55, 5], color: [230, 226, 214]}
  - {id: ac_east, from: [3.45, 5], to: [6, 5], color: [230, 226, 214]}

furniture:
  - {id: table_a, position: [3.0, 0.45, 0], yaw_deg: 90, width: 1.4, depth: 0.7, height: 0.75,
     color: [150, 110, 70]}
  - {id: shelf_b, position: [11.75, 2.5, 0], yaw_deg: 180, width: 1.2, depth: 0.4, height: 1.1,
     texture: fuzz.png, color: [120, 90, 60]}
  - {id: desk_c, position: [3.0, 9.55, 0], yaw_deg: -90, width: 1.6, depth: 0.8, height: 0.75,
     color: [160, 150, 140]}
  - {id: poster_b, position: [9.0, 0.01, 1.1], yaw_deg: 90, width: 0.8, depth: 0.01, height: 0.6,
     texture: fuzz.png}
  - {id: poster_c, position: [0.01, 7.5, 1.1], yaw_deg: 0, width: 0.87, depth: 0.01, height: 0.6,
     texture: fuzz.png}

nodes:
  - {id: 1, position: [1.5, 1.5]}
  - {id: 2, position: [4.5, 1.5]}
  - {id: 3, position: [1.5, 3.5]}
  - {id: 4, position: [4.5, 3.5]}
  - {id: 5, position: [7.5, 1.5]}
  - {id: 6, position: [10.5, 1.5]}
  - {id: 7, position: [7.5, 3.5]}
  - {id: 8, position: [10.5, 3.5]}
  - {id: 10, position: [6.0, 2.5], door: true}
  - {id: 11, position: [3.0, 5.0], door: true}
  - {id: 12, position: [1.5, 6.5]}
  - {id: 13, position: [4.5, 6.5]}
  - {id: 14, position: [1.5, 8.5]}
  - {id: 15, position: [4.5, 8.5]}
edges: [[1, 2], [1, 3], [2, 4], [3, 4], [2, 10], [4, 10], [10, 5], [10, 7], [5, 6], [5, 7],
        [6, 8], [7, 8], [3, 11], [4, 11], [11, 12], [11, 13], [12, 13], [12, 14], [13, 15],
        [14, 15]]
doors:
  - {id: door_ab, node: 10, width: 0.9}
  - {id: door_ac, node: 11, width: 0.9}

objects:
  - {name: book, texture: fuzz.png, width: 0.25, height: 0.20, depth: 0.04,
     position: [11.70, 2.3, 1.1], yaw_deg: 180}
  - {name: rice, texture: fuzz.png, width: 0.19, height: 0.13, depth: 0.07,
     position: [3.0, 0.5, 0.75], yaw_deg: 90}
  - {name: mousepad, texture: fuzz.png, texture_crop: [0, 0, 16, 16], width: 0.22,
     height: 0.18, depth: 0.01, position: [2.7, 9.4, 0.75], yaw_deg: -90}
  - {name: cup, texture: fuzz.png, texture_crop: [0, 0, 16, 16], width: 0.10, height: 0.14,
     depth: 0.10, position: [3.4, 9.4, 0.75], yaw_deg: -90}
  - {name: robot, texture: fuzz.png, width: 0.55, height: 0.63, depth: 0.50,
     position: [0.7, 4.2, 0.0], yaw_deg: -30}
  - {name: trackball, texture: fuzz.png, width: 0.20, height: 0.15, depth: 0.12,
     position: [9.0, 4.7, 0.0], yaw_deg: -90}

start: {node: 1, yaw_deg: 0}
