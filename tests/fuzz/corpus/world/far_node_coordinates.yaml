# Objects in front of a plain white wall.
# The paper's section 4.1 setup: five test objects on a stand in front of the back wall, their
# front faces in the plane x = 4.0, 0.5 m apart (y = -1.0 .. 1.0). Node k (1..8) stands at
# distance 0.5 * k m from that plane on the line y = 0; the evaluation picks the distance by
# picking the node, and an object by panning (or by the robot's y). Format: docs/world_format.md.
name: eval_wall
floor: {color: [128, 120, 110]}
ceiling: {height: 2.6}

walls:
  - {id: back, from: [4.5, 2.5], to: [4.5, -2.5], color: [245, 245, 242]}
  - {id: south, from: [4.5, -2.5], to: [-0.5, -2.5], color: [236, 236, 232]}
  - {id: west, from: [-0.5, -2.5], to: [-0.5, 2.5], color: [236, 236, 232]}
  - {id: north, from: [-0.5, 2.5], to: [4.5, 2.5], color: [236, 236, 232]}

furniture:
  - {id: stand, position: [4.2, 0, 0], yaw_deg: 180, width: 3.0, depth: 0.4, height: 0.75,
     color: [240, 240, 238]}

nodes:
  - {id: 1, position: [3.5, 0]}
  - {id: 2, position: [3.0, 0]}
  - {id: 3, position: [2.5, 0]}
  - {id: 4, position: [2.0, 0]}
  - {id: 5, position: [77777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777771.5, 0]}
  - {id: 6, position: [1.0, 0]}
  - {id: 7, position: [0.5, 0]}
  - {id: 8, position: [0.0, 0]}
edges: [[1, 2], [2, 3], [3, 4], [4, 5], [5, 6], [6, 7], [7, 8]]

objects:
  - {name: cup, texture: fuzz.png, texture_crop: [0, 0, 16, 16], width: 0.10, height: 0.14,
     depth: 0.10, position: [4.05, 1.0, 0.75], yaw_deg: 180}
  - {name: trackball, texture: fuzz.png, width: 0.20, height: 0.15, depth: 0.12,
     position: [4.06, 0.5, 0.75], yaw_deg: 180}
  - {name: rice, texture: fuzz.png, width: 0.19, height: 0.13, depth: 0.07,
     position: [4.035, 0.0, 0.75], yaw_deg: 180}
  - {name: book, texture: fuzz.png, width: 0.25, height: 0.20, depth: 0.04,
     position: [4.02, -0.5, 0.75], yaw_deg: 180}
  - {name: mousepad, texture: fuzz.png, texture_crop: [0, 0, 16, 16], width: 0.22,
     height: 0.18, depth: 0.01, position: [4.005, -1.0, 0.75], yaw_deg: 180}

start: {node: 8, yaw_deg: 0}
