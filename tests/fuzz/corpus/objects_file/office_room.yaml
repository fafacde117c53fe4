# The objects the robot knows in office_room.yaml (docs/objects_format.md): names, sizes in
# metres (the face the photo shows: width x height, and depth), and the photos to train with.
# Nothing here says where an object is: the search finds that out.
objects:
  - {name: book, width: 0.25, height: 0.20, depth: 0.04, photos: [fuzz.png]}
  - {name: rice, width: 0.19, height: 0.13, depth: 0.07, photos: [fuzz.png]}
  - {name: mousepad, width: 0.22, height: 0.18, depth: 0.01,
     photos: [{file: fuzz.png, crop: [0, 0, 16, 16]}]}
  - {name: cup, width: 0.10, height: 0.14, depth: 0.10,
     photos: [{file: fuzz.png, crop: [0, 0, 16, 16]}]}
  - {name: robot, width: 0.55, height: 0.63, depth: 0.50, photos: [fuzz.png]}
  - {name: trackball, width: 0.20, height: 0.15, depth: 0.12, photos: [fuzz.png]}
