# A building drawn by `ib2c world generate --seed 5`.
ib2c: 1
world: "building_5"
doc: "6 rooms on a grid, doorways between them, furniture (`ib2c world generate --seed 5`); no goals."
walls:
  - {from: [0.0, 0.0], to: [8.79, 0.0]}
  - {from: [8.79, 0.0], to: [8.79, 6.33]}
  - {from: [8.79, 6.33], to: [0.0, 6.33]}
  - {from: [0.0, 6.33], to: [0.0, 0.0]}
  - {from: [3.14, 0.0], to: [3.14, 1.105]}
  - {from: [3.14, 2.135], to: [3.14, 3.342]}
  - {from: [0.0, 3.342], to: [1.125, 3.342]}
  - {from: [2.193, 3.342], to: [3.14, 3.342]}
  - {from: [3.14, 3.342], to: [3.14, 6.33]}
  - {from: [6.403, 0.0], to: [6.403, 1.222]}
  - {from: [6.403, 2.226], to: [6.403, 3.342]}
  - {from: [3.14, 3.342], to: [4.454, 3.342]}
  - {from: [5.326, 3.342], to: [6.403, 3.342]}
  - {from: [6.403, 3.342], to: [6.403, 4.448]}
  - {from: [6.403, 5.475], to: [6.403, 6.33]}
  - {from: [6.403, 3.342], to: [7.226, 3.342]}
  - {from: [8.314, 3.342], to: [8.79, 3.342]}
doors:
  - {from: [3.14, 1.105], to: [3.14, 2.135], open: true}
  - {from: [1.125, 3.342], to: [2.193, 3.342], open: true}
  - {from: [6.403, 1.222], to: [6.403, 2.226], open: true}
  - {from: [4.454, 3.342], to: [5.326, 3.342], open: true}
  - {from: [6.403, 4.448], to: [6.403, 5.475], open: true}
  - {from: [7.226, 3.342], to: [8.314, 3.342], open: true}
boxes:
  - {center: [1.673, 2.028], size: [0.518, 0.518], angle: -0.063}
  - {center: [1.246, 6.095], size: [0.946, 0.37]}
  - {center: [8.522, 1.728], size: [0.435, 0.864]}
cylinders:
  - {center: [1.036, 4.379], radius: 0.017}
  - {center: [1.036, 4.961], radius: 0.017}
  - {center: [1.885, 4.379], radius: 0.017}
  - {center: [1.885, 4.961], radius: 0.017}
  - {center: [5.047, 1.113], radius: 0.199}
  - {center: [4.459, 5.291], radius: 0.192}
  - {center: [7.436, 4.422], radius: 0.172}
start: [0.984, 1.471, -2.731]
