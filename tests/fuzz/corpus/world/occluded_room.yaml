# A 7 x 5 m room where a tall shelf (2 m) and a cabinet (1.4 m) hide some object locations from
# some nodes: the rice carton on a low table before the shelf's south face, the book at its north
# face, the trackball box on a side table behind the cabinet, the cup on a table east of the
# shelf; for the occlusion-aware 3D planner. Every object is recognizable from some node by this
# robot (head tilt down to -30 degrees, docs/EVALUATION.md). Format: docs/world_format.md.
name: occluded_room
floor: {color: [120, 112, 104]}
ceiling: {height: 2.6}

walls:
  - {id: south, from: [0, 0], to: [7, 0], color: [222, 218, 206]}
  - {id: east, from: [7, 0], to: [7, 5], color: [205, 214, 222]}
  - {id: north, from: [7, 5], to: [0, 5], color: [222, 218, 206]}
  - {id: west, from: [0, 5], to: [0, 0], color: [214, 208, 196]}

furniture:
  - {id: tall_shelf, position: [3.5, 2.5, 0], yaw_deg: 90, width: 1.6, depth: 0.4, height: 2.0,
     texture: fuzz.png, color: [110, 85, 60]}
  - {id: cabinet, position: [5.5, 1.2, 0], yaw_deg: 180, width: 0.8, depth: 0.5, height: 1.4,
     color: [170, 170, 175]}
  - {id: poster, position: [6.99, 3.5, 1.1], yaw_deg: 180, width: 0.8, depth: 0.01, height: 0.6,
     texture: fuzz.png}
  # Low tables the head can look down on: in front of the shelf's south face, behind the cabinet,
  # and east of the shelf.
  - {id: south_table, position: [3.5, 1.9, 0], yaw_deg: -90, width: 0.8, depth: 0.4, height: 0.5,
     color: [150, 110, 70]}
  - {id: side_table, position: [6.5, 1.5, 0], yaw_deg: -90, width: 0.6, depth: 0.5, height: 0.6,
     color: [150, 110, 70]}
  - {id: east_table, position: [4.7, 2.5, 0], yaw_deg: 0, width: 0.6, depth: 0.4, height: 0.75,
     color: [150, 110, 70]}

nodes:
  - {id: 1, position: [1.0, 1.0]}
  - {id: 2, position: [3.5, 0.8]}
  - {id: 3, position: [6.3, 0.4]}
  - {id: 4, position: [1.0, 4.0]}
  - {id: 5, position: [3.5, 4.2]}
  - {id: 6, position: [6.0, 4.0]}
  - {id: 7, position: [5.9, 2.3]}
edges: [[1, 2], [2, 3], [1, 4], [4, 5], [5, 6], [3, 7], [7, 6]]

objects:
  - {name: rice, texture: fuzz.png, width: 0.19, height: 0.13, depth: 0.07,
     position: [3.5, 1.75, 0.5], yaw_deg: -90}
  - {name: book, texture: fuzz.png, width: 0.25, height: 0.20, depth: 0.04,
     position: [3.0, 2.9, 0.0], yaw_deg: 90}
  - {name: trackball, texture: fuzz.png, width: 0.20, height: 0.15, depth: 0.12,
     position: [6.5, 1.32, 0.6], yaw_deg: -90}
  - {name: mousepad, texture: fuzz.png, texture_crop: [0, 0, 16, 16], width: 0.22,
     height: 0.18, depth: 0.01, position: [5.5, 1.2, 1.4], yaw_deg: 180}
  - {name: cup, texture: fuzz.png, texture_crop: [0, 0, 16, 16], width: 0.10, height: 0.14,
     depth: 0.10, position: [4.8, 2.5, 0.75], yaw_deg: 0}
  - {name: robot, texture: fuzz.png, width: 0.55, height: 0.63, depth: 0.50,
     position: [0.8, 2.5, 0.0], yaw_deg: 0}

start: {node: 1, yaw_deg: 0}
