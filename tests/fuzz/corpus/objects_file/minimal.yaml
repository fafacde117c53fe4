objects:
  - name: cup
    width: 0.1
    height: 0.14
    depth: 0.1
    unique: true
    photos: [fuzz.png, {file: fuzz.png, crop: [2, 2, 8, 8]}]
