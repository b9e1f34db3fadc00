# A building drawn by `ib2c world generate --seed 0`.
ib2c: 1
world: "building_0"
doc: "6 rooms on a grid, doorways between them, furniture (`ib2c world generate --seed 0`); no goals."
walls:
  - {from: [0.0, 0.0], to: [7.756, 0.0]}
  - {from: [7.756, 0.0], to: [7.756, 5.818]}
  - {from: [7.756, 5.818], to: [0.0, 5.818]}
  - {from: [0.0, 5.818], to: [0.0, 0.0]}
  - {from: [2.568, 0.0], to: [2.568, 0.944]}
  - {from: [2.568, 1.872], to: [2.568, 2.76]}
  - {from: [0.0, 2.76], to: [0.949, 2.76]}
  - {from: [1.931, 2.76], to: [2.568, 2.76]}
  - {from: [2.568, 2.76], to: [2.568, 5.818]}
  - {from: [4.8, 0.0], to: [4.8, 1.193]}
  - {from: [4.8, 2.21], to: [4.8, 2.76]}
  - {from: [2.568, 2.76], to: [3.114, 2.76]}
  - {from: [4.198, 2.76], to: [4.8, 2.76]}
  - {from: [4.8, 2.76], to: [4.8, 5.818]}
  - {from: [4.8, 2.76], to: [6.226, 2.76]}
  - {from: [7.287, 2.76], to: [7.756, 2.76]}
doors:
  - {from: [2.568, 0.944], to: [2.568, 1.872], open: true}
  - {from: [0.949, 2.76], to: [1.931, 2.76], open: true}
  - {from: [4.8, 1.193], to: [4.8, 2.21], open: true}
  - {from: [3.114, 2.76], to: [4.198, 2.76], open: true}
  - {from: [6.226, 2.76], to: [7.287, 2.76], open: true}
boxes:
  - {center: [6.243, 0.271], size: [1.008, 0.443]}
  - {center: [5.062, 4.246], size: [0.424, 1.071]}
cylinders:
  - {center: [1.346, 1.097], radius: 0.212}
  - {center: [3.884, 1.037], radius: 0.123}
  - {center: [3.625, 4.675], radius: 0.164}
  - {center: [6.657, 1.537], radius: 0.149}
  - {center: [6.334, 3.809], radius: 0.171}
start: [1.243, 3.897, -2.483]
