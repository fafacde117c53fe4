# The default world: one office room of 6.0 x 5.5 m (33 m2) like the paper's Figure 1, with nine
# navigation nodes and the paper's test objects (section 4) at floor, table and shelf heights.
# Format: docs/world_format.md. Textures: Debian's opencv-doc photographs.
name: office_room
texture_dir: /usr/share/doc/opencv-doc/examples/data
# What its robot knows of these objects (the search reads that file, never this one).
objects_file: ../objects/office_room.yaml

floor: {color: [128, 116, 100]}
ceiling: {height: 2.6, color: [236, 236, 232]}

walls:
  - {id: south, from: [0.0, 0.0], to: [6.0, 0.0], height: 2.6, color: [222, 218, 206]}
  - {id: east, from: [6.0, 0.0], to: [6.0, 5.5], height: 2.6, color: [205, 214, 222]}
  - {id: north, from: [6.0, 5.5], to: [0.0, 5.5], height: 2.6, color: [222, 218, 206]}
  - {id: west, from: [0.0, 5.5], to: [0.0, 0.0], height: 2.6, color: [214, 208, 196]}

furniture:
  - {id: table, position: [4.6, 4.4, 0.0], yaw_deg: -90, width: 1.6, depth: 0.8, height: 0.75,
     color: [150, 110, 70]}
  - {id: shelf, position: [0.25, 2.5, 0.0], yaw_deg: 0, width: 1.2, depth: 0.4, height: 1.1,
     texture: left.jpg, color: [120, 90, 60]}
  # Posters: busy photographs on the walls, clutter for the attention mechanism.
  - {id: poster_building, position: [5.99, 2.2, 1.1], yaw_deg: 180, width: 0.87, depth: 0.01,
     height: 0.6, texture: building.jpg}
  - {id: poster_home, position: [2.6, 0.01, 1.0], yaw_deg: 90, width: 0.8, depth: 0.01,
     height: 0.6, texture: home.jpg}
  - {id: poster_leuven, position: [1.6, 5.49, 1.2], yaw_deg: -90, width: 0.75, depth: 0.01,
     height: 0.56, texture: leuvenA.jpg}

nodes:
  - {id: 1, position: [1.0, 1.8]}
  - {id: 2, position: [3.0, 1.2]}
  - {id: 3, position: [5.0, 1.8]}
  - {id: 4, position: [1.4, 3.4]}
  - {id: 5, position: [3.0, 3.0]}
  - {id: 6, position: [4.8, 3.2]}
  - {id: 7, position: [2.2, 4.8]}
  - {id: 8, position: [3.3, 4.6]}
  # Dropped half way along the 2-3 corridor, as the robot drops nodes every metre or so while
  # mapping; without it the trackball on the floor was 1.21 m from node 3 (37 degrees below the
  # camera, beyond the head's -30 degree tilt) and at least 2.55 m from every other node.
  - {id: 9, position: [4.0, 1.5]}
edges: [[1, 2], [2, 9], [9, 3], [1, 4], [2, 5], [3, 6], [4, 5], [5, 6], [4, 7], [5, 8],
        [7, 8]]

objects:
  - {name: book, texture: starry_night.jpg, width: 0.25, height: 0.20, depth: 0.04,
     position: [0.30, 2.2, 1.1], yaw_deg: 0}
  - {name: rice, texture: box.png, width: 0.19, height: 0.13, depth: 0.07,
     position: [4.2, 4.2, 0.75], yaw_deg: -90}
  - {name: mousepad, texture: baboon.jpg, texture_crop: [0, 46, 512, 420], width: 0.22,
     height: 0.18, depth: 0.01, position: [4.9, 4.15, 0.75], yaw_deg: -100}
  - {name: cup, texture: fruits.jpg, texture_crop: [86, 0, 340, 480], width: 0.10, height: 0.14,
     depth: 0.10, position: [4.55, 4.3, 0.75], yaw_deg: -80}
  - {name: robot, texture: ml.png, width: 0.55, height: 0.63, depth: 0.50,
     position: [1.0, 0.6, 0.0], yaw_deg: 60}
  - {name: trackball, texture: board.jpg, width: 0.20, height: 0.15, depth: 0.12,
     position: [5.5, 0.7, 0.0], yaw_deg: 150}

start: {node: 1, yaw_deg: 0}
